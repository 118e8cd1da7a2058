// Trials made at test time: a big one (many markers, many gaps) whose auto
// fill runs long enough to be interrupted, small non-marker files (a PNG, a
// ZIP) built byte by byte, one subject's trials to train on each other (also
// used by tests/js), and a trial in metres.
import { writeFileSync } from 'node:fs';
import { crc32, deflateSync } from 'node:zlib';
import { zipSync } from 'fflate';

// 5 frames, 2 markers, marker A missing in frame 3.
// (A is never exactly 0, 0, 0: the reader warns about such a marker.)
export const TINY_TRC =
  'PathFileType\t4\t(X/Y/Z)\ttiny.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n' +
  '100\t100\t5\t2\tmm\t100\t1\t5\nFrame#\tTime\tA\t\t\tB\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\n' +
  [0, 1, 2, 3, 4]
    .map((f) => `${f + 1}\t${f / 100}\t${f === 2 ? '\t\t' : `${f}\t${2 * f}\t${3 * f + 1}`}\t${10 + f}\t1\t2`)
    .join('\n') +
  '\n';

// Drops text files ([[name, text], ...]) on the page's stage, as a user's
// drag and drop does; resolves once the drop event has been dispatched.
export function dropFiles(page, files) {
  return page.evaluate((list) => {
    const dt = new DataTransfer();
    for (const [name, text] of list) dt.items.add(new File([text], name, { type: 'text/plain' }));
    const target = document.querySelector('.stage');
    for (const type of ['dragenter', 'dragover', 'drop'])
      target.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, files);
}

// The six header lines of a tab TRC of `names` at 100 Hz, `frames` frames
// numbered from `firstFrame`, in `units` (the last one empty).
function trcHeader(file, names, frames, { units = 'mm', firstFrame = 1 } = {}) {
  return [
    `PathFileType\t4\t(X/Y/Z)\t${file}`,
    'DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames',
    `100\t100\t${frames}\t${names.length}\t${units}\t100\t${firstFrame}\t${frames}`,
    ['Frame#', 'Time', ...names.flatMap((n) => [n, '', ''])].join('\t'),
    ['', '', ...names.flatMap((_, i) => [`X${i + 1}`, `Y${i + 1}`, `Z${i + 1}`])].join('\t'),
    '',
  ];
}

// A tab TRC of `markers` x `frames` at 100 Hz, mm. Markers move together
// (a few shared sinusoids), so PCA has structure to use; every even marker
// has 40-frame gaps every 1500 frames. Written to `path`; returns its size.
export function writeBigTrc(path, markers = 120, frames = 8000) {
  const names = Array.from({ length: markers }, (_, i) => `M${i + 1}`);
  const lines = trcHeader('big.trc', names, frames);
  for (let f = 0; f < frames; f++) {
    const t = f / 100;
    const row = [f + 1, t.toFixed(2)];
    for (let m = 0; m < markers; m++) {
      if (m % 2 === 0 && (f + 97 * m) % 1500 < 40) {
        row.push('', '', '');
        continue;
      }
      const s = m % 5;
      const k = Math.floor(m / 5);
      const a = Math.sin(Math.PI * t + s) * 100;
      const b = Math.cos(0.6 * Math.PI * t + k) * 80;
      row.push((a + 10 * m).toFixed(2), (b + 5 * s).toFixed(2), (1000 + a * 0.3 + b * 0.2 + 20 * k).toFixed(2));
    }
    lines.push(row.join('\t'));
  }
  const text = lines.join('\n') + '\n';
  writeFileSync(path, text);
  return text.length;
}

// One subject: 8 markers moving with three shared motions; frames
// [from, from + frames) of its recording, marker `gapped` missing from frame
// `missingFrom` on (-1: none), with `prefix` before every marker name. Trials
// of one subject train each other's fills. Returns the TRC's text.
export function subjectTrc({ from = 0, frames = 300, gapped = -1, missingFrom = 0, prefix = '' } = {}) {
  const names = Array.from({ length: 8 }, (_, i) => `${prefix}M${i + 1}`);
  const lines = trcHeader('t.trc', names, frames);
  for (let k = 0; k < frames; k++) {
    const s = (from + k) / 100;
    const lat = [
      Math.sin(2 * Math.PI * 0.7 * s),
      Math.cos(2 * Math.PI * 0.31 * s),
      Math.sin(2 * Math.PI * 1.3 * s + 0.5),
    ];
    const cells = [k + 1, (k / 100).toFixed(2)];
    for (let m = 0; m < 8; m++)
      for (let a = 0; a < 3; a++) {
        if (m === gapped && k >= missingFrom) {
          cells.push('');
          continue;
        }
        let v = 100 * Math.sin(m * 3 + a) + 20 * s;
        for (let j = 0; j < 3; j++) v += 40 * Math.sin(1 + m * 7 + a * 5 + j * 11) * lat[j];
        cells.push(v.toFixed(5));
      }
    lines.push(cells.join('\t'));
  }
  return lines.join('\n') + '\n';
}

function chunk(type, data) {
  const head = Buffer.alloc(8);
  head.writeUInt32BE(data.length, 0);
  head.write(type, 4, 'latin1');
  const crc = Buffer.alloc(4);
  crc.writeUInt32BE(crc32(Buffer.concat([Buffer.from(type, 'latin1'), data])), 0);
  return Buffer.concat([head, data, crc]);
}

// A valid 2 x 2 RGB PNG.
export function tinyPng() {
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(2, 0);
  ihdr.writeUInt32BE(2, 4);
  ihdr[8] = 8; // bit depth
  ihdr[9] = 2; // RGB
  const rows = Buffer.from([0, 255, 0, 0, 0, 255, 0, 0, 0, 0, 255, 255, 255, 255]);
  return Buffer.concat([
    Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]),
    chunk('IHDR', ihdr),
    chunk('IDAT', deflateSync(rows)),
    chunk('IEND', Buffer.alloc(0)),
  ]);
}

// A ZIP archive holding `name` with `text` (what a user gets from a download
// of zipped lab data).
export function zipOf(name, text) {
  return Buffer.from(zipSync({ [name]: new TextEncoder().encode(text) }));
}

// A tab TRC in metres whose frames the file numbers from `firstFrame`:
// `markers` markers on one moving, turning body (so PCA and rigid fits have
// structure to use), at 100 Hz, written with 6 decimals (1 µm). `gaps`:
// [[marker, start (0-based), length], ...] left empty; `knocked`: [[marker,
// start, length, dx (m)], ...] measured `dx` off along X (a marker knocked
// loose, a ghost: what the core lists as suspect frames).
export function metresTrc({ markers = 8, frames = 400, firstFrame = 1001, gaps = [[2, 150, 30]], knocked = [] } = {}) {
  const names = Array.from({ length: markers }, (_, i) => `M${i + 1}`);
  const lines = trcHeader('metres.trc', names, frames, { units: 'm', firstFrame });
  const missing = (m, f) => gaps.some(([gm, start, length]) => gm === m && f >= start && f < start + length);
  for (let f = 0; f < frames; f++) {
    const t = f / 100;
    const turn = 0.4 * Math.sin(0.7 * Math.PI * t);
    const [c, s] = [Math.cos(turn), Math.sin(turn)];
    const move = [
      0.6 * t + 0.05 * Math.sin(2 * Math.PI * t),
      0.1 * Math.sin(0.9 * Math.PI * t),
      0.02 * Math.sin(4 * t),
    ];
    const row = [f + firstFrame, t.toFixed(2)];
    for (let m = 0; m < markers; m++) {
      if (missing(m, f)) {
        row.push('', '', '');
        continue;
      }
      // a body 0.4 m long, 0.3 m wide, 1.5 m tall; each marker wobbles a little on its own
      const p = [0.4 * ((m % 4) / 3 - 0.5), 0.3 * ((m % 2) - 0.5), 0.8 + 0.1 * m];
      const wobble = 0.002 * Math.sin(3 * t + m);
      const off = knocked.reduce(
        (sum, [km, start, length, dx]) => (km === m && f >= start && f < start + length ? sum + dx : sum),
        0,
      );
      const x = c * p[0] - s * p[1] + move[0] + wobble + off;
      const y = s * p[0] + c * p[1] + move[1];
      const z = p[2] + move[2] + wobble;
      row.push(x.toFixed(6), y.toFixed(6), z.toFixed(6));
    }
    lines.push(row.join('\t'));
  }
  return lines.join('\n') + '\n';
}

// A TRC (mm) whose exporter wrote lost markers as 0, 0, 0: 6 markers moving
// together, 200 frames at 100 Hz; `zeros`: [[marker, start (0-based),
// length], ...] written as 0.000 0.000 0.000. Read as positions by default;
// as gaps with the CLI's --zeros-missing (the page's "0, 0, 0 is a gap").
// `gaps`: [[marker, start, length], ...] written as empty cells (real gaps).
export function zerosTrc({
  zeros = [
    [1, 60, 30],
    [3, 150, 10],
  ],
  gaps = [],
} = {}) {
  const names = ['HEAD', 'LSHO', 'RSHO', 'LHIP', 'RHIP', 'SACR'];
  const frames = 200;
  const lines = trcHeader('zeros.trc', names, frames);
  const zero = (m, f) => zeros.some(([zm, start, length]) => zm === m && f >= start && f < start + length);
  const empty = (m, f) => gaps.some(([gm, start, length]) => gm === m && f >= start && f < start + length);
  for (let f = 0; f < frames; f++) {
    const t = f / 100;
    const row = [f + 1, t.toFixed(2)];
    for (let m = 0; m < names.length; m++) {
      if (zero(m, f)) {
        row.push('0.000', '0.000', '0.000');
        continue;
      }
      if (empty(m, f)) {
        row.push('', '', '');
        continue;
      }
      const x = 800 * t + 100 * (m % 3) + 20 * Math.sin(2 * Math.PI * t + m);
      const y = 150 * (m % 2) + 30 * Math.sin(Math.PI * t);
      const z = 1700 - 250 * m + 15 * Math.cos(2 * Math.PI * t + 0.5 * m);
      row.push(x.toFixed(3), y.toFixed(3), z.toFixed(3));
    }
    lines.push(row.join('\t'));
  }
  return lines.join('\n') + '\n';
}
