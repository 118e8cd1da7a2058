// Shared by the build and the tests: where the real recordings are, and how
// to make the paper's test variant of a trial (one marker deleted for the
// last part of the trial) without touching the original file.
import { existsSync, statSync } from 'node:fs';
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

export const repoRoot = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');

// $GAPLESS_DATA, else ../shared/data beside the checkout; null if absent.
export function dataDir() {
  const dir = process.env.GAPLESS_DATA || resolve(repoRoot, '..', 'shared', 'data');
  return existsSync(dir) && statSync(dir).isDirectory() ? dir : null;
}

export const BALANCE_TRIAL = 'federolf2013/OneLegBalancing_18seconds_noGaps.trc';
export const BALANCE_MARKER = 'RKNE';
export const GAPPY_TRIAL = 'opensim-core/dataWithBlanksForMissingMarkers.trc';
// A Vicon Nexus CSV export with interior gaps (all fillable).
export const CSV_TRIAL = 'pyomeca/markers.csv';

// Blanks the cells of `marker` in every data row from frame index
// floor(keepFraction * frames) on, in a tab-separated TRC; every other byte
// stays as it was.
export function deleteMarkerTail(text, marker, keepFraction = 0.5) {
  const eol = text.includes('\r\n') ? '\r\n' : '\n';
  const lines = text.split(eol);
  const names = lines[3].split('\t');
  const column = names.indexOf(marker);
  if (column < 0) throw new Error(`marker ${marker} not in the TRC header`);
  // Names sit at columns 2, 5, 8, ... (Frame#, Time, then X Y Z per marker).
  let first = 5;
  while (first < lines.length && !/^\s*\d/.test(lines[first])) first++;
  let last = lines.length - 1;
  while (last > first && !/^\s*\d/.test(lines[last])) last--;
  const frames = last - first + 1;
  const keep = Math.floor(keepFraction * frames);
  for (let i = first + keep; i <= last; i++) {
    const cells = lines[i].split('\t');
    cells[column] = cells[column + 1] = cells[column + 2] = '';
    lines[i] = cells.join('\t');
  }
  return { text: lines.join(eol), frames, keep, column: (column - 2) / 3 };
}

// The native CLI for reference outputs: $GAPLESS_CLI, else the lead's
// build/cli/gapless; null when neither exists.
export function cliPath() {
  const candidates = [process.env.GAPLESS_CLI, resolve(repoRoot, 'build', 'cli', 'gapless')].filter(Boolean);
  return candidates.find((p) => existsSync(p)) || null;
}

// The numbers of every line that starts with one (TRC or CSV data rows, and
// header lines such as the rate), split at tabs or commas; empty -> NaN.
export function numericRows(text) {
  const rows = [];
  for (const line of text.split(/\r?\n/)) {
    if (!/^\s*\d/.test(line)) continue;
    rows.push(line.split(/\t|,/).map((c) => (c.trim() === '' ? NaN : Number(c))));
  }
  return rows;
}

// Two tables of text compared cell by cell, allowing a difference of one unit
// in a cell's last written decimal (a double that lands within rounding of a
// printing boundary can print either way when native and wasm round the last
// bits differently). Returns {shapeMismatch, nanMismatch, flips (cells that
// differ by at most that unit), beyond (cells that differ by more), maxDiff,
// cells}.
export function compareTextCells(aText, bText) {
  const cells = (text) =>
    text
      .split(/\r?\n/)
      .filter((line) => /^\s*\d/.test(line))
      .map((line) => line.split(/\t|,/));
  const a = cells(aText);
  const b = cells(bText);
  const shapeMismatch = a.length !== b.length || a.some((row, i) => row.length !== b[i]?.length);
  let nanMismatch = 0;
  let flips = 0;
  let beyond = 0;
  let maxDiff = 0;
  let count = 0;
  for (let i = 0; i < Math.min(a.length, b.length); i++) {
    for (let j = 0; j < Math.min(a[i].length, b[i].length); j++) {
      count++;
      const x = a[i][j].trim() === '' ? NaN : Number(a[i][j]);
      const y = b[i][j].trim() === '' ? NaN : Number(b[i][j]);
      if (Number.isNaN(x) || Number.isNaN(y)) {
        if (Number.isNaN(x) !== Number.isNaN(y)) nanMismatch++;
        continue;
      }
      const d = Math.abs(x - y);
      maxDiff = Math.max(maxDiff, d);
      if (d <= 1e-9) continue;
      const decimals = (b[i][j].trim().split(/[eE]/)[0].split('.')[1] || '').length;
      if (d <= 1.000001 * 10 ** -decimals) flips++;
      else beyond++;
    }
  }
  return { shapeMismatch, nanMismatch, flips, beyond, maxDiff, cells: count };
}

// Max |a - b| over two parsed tables; NaN must match NaN. Returns
// {maxDiff, nanMismatch, shapeMismatch}.
export function compareTables(a, b) {
  let maxDiff = 0;
  let nanMismatch = 0;
  const shapeMismatch = a.length !== b.length || a.some((row, i) => row.length !== b[i]?.length);
  for (let i = 0; i < Math.min(a.length, b.length); i++) {
    for (let j = 0; j < Math.min(a[i].length, b[i].length); j++) {
      const x = a[i][j];
      const y = b[i][j];
      if (Number.isNaN(x) || Number.isNaN(y)) {
        if (Number.isNaN(x) !== Number.isNaN(y)) nanMismatch++;
      } else {
        maxDiff = Math.max(maxDiff, Math.abs(x - y));
      }
    }
  }
  return { maxDiff, nanMismatch, shapeMismatch };
}

// Two reports of the core (the page's or the module's reportJson, and the
// CLI's --report), parsed, compared strictly after deleting only what names
// the run (file, output) and its time (fill_ms). -> every difference,
// grouped by key (array indices as []): {key, count, maxRelative (for
// numbers), example: [path, wasm, CLI]}; [] when the two are the same JSON.
export function reportDifferences(wasm, native) {
  const a = { ...wasm };
  const b = { ...native };
  for (const key of ['file', 'output', 'fill_ms']) {
    delete a[key];
    delete b[key];
  }
  const groups = new Map();
  const note = (path, x, y) => {
    const key = path.replace(/\[\d+\]/g, '[]');
    const g = groups.get(key) || { key, count: 0, maxRelative: 0, example: null };
    const rel =
      typeof x === 'number' && typeof y === 'number' ? Math.abs(x - y) / Math.max(Math.abs(y), Number.MIN_VALUE) : null;
    g.count++;
    if (rel === null) g.maxRelative = null;
    if (!g.example || (rel !== null && g.maxRelative !== null && rel >= g.maxRelative)) {
      if (rel !== null && g.maxRelative !== null) g.maxRelative = rel;
      g.example = [path, x, y];
    }
    groups.set(key, g);
  };
  const walk = (x, y, path) => {
    const objects = x !== null && y !== null && typeof x === 'object' && typeof y === 'object';
    if (!objects || Array.isArray(x) !== Array.isArray(y)) {
      if (!Object.is(x, y)) note(path || '.', x, y);
      return;
    }
    if (Array.isArray(x)) {
      for (let k = 0; k < Math.max(x.length, y.length); k++) walk(x[k], y[k], `${path}[${k}]`);
      return;
    }
    if (JSON.stringify(Object.keys(x)) !== JSON.stringify(Object.keys(y)))
      note(`${path} (keys)`, Object.keys(x), Object.keys(y));
    for (const k of new Set([...Object.keys(x), ...Object.keys(y)])) walk(x[k], y[k], `${path}.${k}`);
  };
  walk(a, b, '');
  const out = [...groups.values()];
  if (!out.length && JSON.stringify(a) !== JSON.stringify(b))
    out.push({ key: '(text)', count: 1, maxRelative: null, example: ['', JSON.stringify(a), JSON.stringify(b)] });
  return out;
}

// A real occlusion pattern imposed on a gap-free tab-separated TRC (as
// bench/bench_accuracy.cpp's section 3 does, in a simpler, deterministic
// form): `pattern` is `gapless info --json` of another recording. Target
// marker j takes the gaps of the pattern's gapped marker (j + seed) mod n,
// but a third of the markers stay whole; a longer pattern contributes a
// window of the target's length (its start set by the seed), a shorter one
// keeps its gap lengths with starts scaled; edge gaps stay at the edges.
// Blanks the punched cells and keeps every other byte. Returns {text, punched
// (samples)}.
export function imposePattern(text, pattern, seed) {
  const eol = text.includes('\r\n') ? '\r\n' : '\n';
  const lines = text.split(eol);
  let first = 5;
  while (first < lines.length && !/^\s*\d/.test(lines[first])) first++;
  let last = lines.length - 1;
  while (last > first && !/^\s*\d/.test(lines[last])) last--;
  const frames = last - first + 1;
  const markers = (lines[first].split('\t').length - 2) / 3;
  const byMarker = new Map(pattern.markers.map((n) => [n, []]));
  for (const g of pattern.gaps) byMarker.get(g.marker).push(g);
  // Occlusions only: a label never measured at all is not one.
  const gapped = pattern.markers.filter((n) => {
    const gaps = byMarker.get(n);
    return gaps.length > 0 && !gaps.some((g) => g.start === 0 && g.end === pattern.frames - 1);
  });
  const longer = pattern.frames >= frames;
  const window = longer ? (seed * 997) % (pattern.frames - frames + 1) : 0;
  const scale = longer ? 1 : frames / pattern.frames;
  let punched = 0;
  for (let j = 0; j < markers; j++) {
    if ((j * 7 + seed) % 3 === 0) continue;
    for (const g of byMarker.get(gapped[(j + seed) % gapped.length])) {
      let a = longer ? g.start - window : Math.round(g.start * scale);
      let b = longer ? g.end - window : a + (g.end - g.start);
      if (g.start === 0) a = 0;
      if (g.end === pattern.frames - 1) b = frames - 1;
      for (let f = Math.max(0, a); f <= Math.min(frames - 1, b); f++) {
        const cells = lines[first + f].split('\t');
        const c = 2 + 3 * j;
        if (cells[c] !== '') punched++;
        cells[c] = cells[c + 1] = cells[c + 2] = '';
        lines[first + f] = cells.join('\t');
      }
    }
  }
  return { text: lines.join(eol), punched };
}
