// What kind of file the user dropped, from its first bytes (content first,
// the name only as a hint). The core's reader decides what it can parse; this
// only names the problem when it cannot ("a PNG image", "a C3D file", ...).

const SIGNATURES = [
  { kind: 'png', label: 'a PNG image', test: (b) => b[0] === 0x89 && b[1] === 0x50 && b[2] === 0x4e && b[3] === 0x47 },
  { kind: 'jpeg', label: 'a JPEG image', test: (b) => b[0] === 0xff && b[1] === 0xd8 && b[2] === 0xff },
  {
    kind: 'pdf',
    label: 'a PDF document',
    test: (b) => b[0] === 0x25 && b[1] === 0x50 && b[2] === 0x44 && b[3] === 0x46,
  },
  {
    kind: 'zip',
    label: 'a ZIP archive (or an Office document)',
    test: (b) => b[0] === 0x50 && b[1] === 0x4b && b[2] === 0x03 && b[3] === 0x04,
  },
  { kind: 'gzip', label: 'a gzip archive', test: (b) => b[0] === 0x1f && b[1] === 0x8b },
  { kind: 'mat', label: 'a MATLAB .mat file', test: (b) => ascii(b, 0, 6) === 'MATLAB' },
  // C3D: first byte = parameter block number, second byte 0x50.
  { kind: 'c3d', label: 'a C3D file', test: (b) => b.length >= 512 && b[1] === 0x50 && b[0] >= 1 && b[0] <= 127 },
];

function ascii(bytes, start, length) {
  let s = '';
  for (let i = start; i < Math.min(bytes.length, start + length); i++) s += String.fromCharCode(bytes[i]);
  return s;
}

// UTF-16 (what Windows Notepad and Excel's "Unicode text" save): a byte
// order mark, or ASCII with a NUL in every other byte.
function isUtf16(b) {
  if (b.length >= 2 && ((b[0] === 0xff && b[1] === 0xfe) || (b[0] === 0xfe && b[1] === 0xff))) return true;
  const n = Math.min(b.length, 256) & ~1;
  if (n < 8) return false;
  let even = 0;
  let odd = 0;
  for (let i = 0; i < n; i += 2) {
    if (b[i] === 0) even++;
    if (b[i + 1] === 0) odd++;
  }
  const pairs = n / 2;
  return (odd === pairs && even === 0) || (even === pairs && odd === 0);
}

export function extensionOf(name) {
  const m = /\.([A-Za-z0-9]+)$/.exec(String(name || ''));
  return m ? m[1].toLowerCase() : '';
}

// {kind, label, text}: kind is 'trc', 'csv', 'c3d', 'png', ..., 'text' or
// 'binary'; text says whether the content looks like text.
export function detectFileType(bytes, name = '') {
  const b = bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes);
  if (b.length === 0) return { kind: 'empty', label: 'an empty file', text: false };
  for (const sig of SIGNATURES) {
    if (sig.test(b)) return { kind: sig.kind, label: sig.label, text: false };
  }
  const head = b.subarray(0, Math.min(b.length, 4096));
  if (isUtf16(head)) return { kind: 'utf16', label: 'UTF-16 text', text: false };
  let controls = 0;
  for (const c of head) {
    if (c === 0) return { kind: 'binary', label: 'a binary file', text: false };
    if (c < 9 || (c > 13 && c < 32)) controls++;
  }
  if (controls > head.length * 0.05) return { kind: 'binary', label: 'a binary file', text: false };
  const start = new TextDecoder().decode(head).replace(/^\uFEFF/, '');
  if (/^PathFileType\b/i.test(start)) return { kind: 'trc', label: 'a TRC file', text: true };
  const ext = extensionOf(name);
  const firstLine = start.split(/\r?\n/, 1)[0];
  if (ext === 'trc') return { kind: 'trc', label: 'a TRC file', text: true };
  if (ext === 'csv' || /^(Trajectories|Points)\b/.test(firstLine) || /[,;]/.test(firstLine)) {
    return { kind: 'csv', label: 'a CSV file', text: true };
  }
  return { kind: 'text', label: 'a text file', text: true };
}

// The sentence shown when a file cannot be read: the file, the reader's own
// reason, and what the file looks like when that adds something the reason
// and the name do not already say. One sentence, nothing said twice (it was
// 'Cannot read "e.trc": empty file. It looks like an empty file.').
const TEXT_KINDS = ['trc', 'csv', 'text'];

// Whether `reason` (or the name) already says what `type` would add.
const ALREADY_SAID = {
  empty: () => true,
  binary: (reason) => /not a text file|\bbinary\b/i.test(reason),
  c3d: (reason, name) => /\bC3D\b/.test(reason) || extensionOf(name) === 'c3d',
  utf16: (reason) => /UTF-?16/i.test(reason),
};

const LOOKS = {
  utf16: 'it looks like UTF-16 text (save it as UTF-8 and open that)',
};

export function describeReadError(name, type, message) {
  const kind = type && type.kind;
  let reason = String(message || 'unknown reason')
    .trim()
    .replace(/[.\s]+$/, '');
  if (kind === 'empty') reason = 'the file is empty (0 bytes)';
  else if (/^empty file$/i.test(reason)) {
    reason = TEXT_KINDS.includes(kind)
      ? 'the file is empty (it holds only spaces and blank lines)'
      : 'the file is empty';
  }
  const said = ALREADY_SAID[kind];
  const looks =
    kind && !TEXT_KINDS.includes(kind) && !(said && said(reason, name))
      ? LOOKS[kind] || `it looks like ${type.label}`
      : '';
  return `Cannot read "${name}": ${reason}${looks ? `; ${looks}` : ''}.`;
}

// Formats recognised from their first bytes that are never marker data: the
// page refuses them before the worker sees them (the core would only say
// "not a text file", or take a PNG's "?P" for a C3D header).
const WHAT_TO_DO = {
  png: 'an image holds no marker positions',
  jpeg: 'an image holds no marker positions',
  pdf: 'a document holds no marker positions',
  zip: 'unzip an archive and open the marker file inside; save a spreadsheet as CSV',
  gzip: 'decompress it and open the marker file inside',
  mat: 'in MATLAB, write the marker matrix as CSV (writematrix) or export the trial as TRC, and open that',
};

// null when the content may be a marker file, else the sentence to show.
export function unsupportedFormatMessage(name, type) {
  // 0 bytes: nothing for the reader to judge.
  if (type && type.kind === 'empty') return describeReadError(name, type, 'empty file');
  const advice = type && WHAT_TO_DO[type.kind];
  if (!advice) return null;
  return (
    `Cannot read "${name}": it is not a marker file. It looks like ${type.label}. ` +
    `Gapless reads TRC, C3D, CSV and TSV files; ${advice}.`
  );
}
