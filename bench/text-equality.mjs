// Two builds of Gapless give the same results on text: every double read
// (gapless_bench_text dump: frame numbers, times and samples as 64-bit
// patterns, warnings, what the writers give back) and every CLI output
// (info, --json, fill with --method pca --no-validate and with the default,
// conversions to TRC and CSV, reports, messages, exit codes), byte for byte,
// on every file of ../shared/data and on generated TRC and CSV files with odd
// cells (exponents, a leading '+', many digits, NaN spellings, padding,
// CRLF, tabs and other delimiters; and one bad cell, for the messages).
//
//   node bench/text-equality.mjs --base BUILD_DIR --new BUILD_DIR
//        [--data DIR] [--odd N] [--seed S] [--keep DIR]
//
// BUILD_DIR holds cli/gapless and bench/gapless_bench_text (a CMake build
// directory). Exits 1 on any difference, naming it.
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readdirSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { extname, join, relative } from 'node:path';

const args = { data: join(import.meta.dirname, '..', '..', 'shared', 'data'), odd: 60, seed: 1 };
for (let i = 2; i < process.argv.length; i++) {
  const a = process.argv[i];
  const v = process.argv[++i];
  if (a === '--base') args.base = v;
  else if (a === '--new') args.next = v;
  else if (a === '--data') args.data = v;
  else if (a === '--odd') args.odd = Number(v);
  else if (a === '--seed') args.seed = Number(v);
  else if (a === '--keep') args.keep = v;
  else {
    console.error(`text-equality: unknown argument ${a}`);
    process.exit(2);
  }
}
if (!args.base || !args.next) {
  console.error('usage: node bench/text-equality.mjs --base BUILD_DIR --new BUILD_DIR [--data DIR] [--odd N]');
  process.exit(2);
}

// A small seeded generator (mulberry32): the same files on every run.
let state = args.seed >>> 0;
function random() {
  state = (state + 0x6d2b79f5) >>> 0;
  let t = state;
  t = Math.imul(t ^ (t >>> 15), t | 1);
  t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
  return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
}
const pick = (list) => list[Math.floor(random() * list.length)];
const int = (n) => Math.floor(random() * n);

// One number cell as lab software writes them, and as it should not.
function numberText(value, style) {
  switch (style) {
    case 'fixed':
      return value.toFixed(int(8));
    case 'exp':
      return value.toExponential(int(17)).replace(/e([+-])(\d)$/, 'e$10$2');
    case 'EXP':
      return value.toExponential(int(10)).toUpperCase();
    case 'long':
      return value.toFixed(int(3) + 8) + '0'.repeat(int(12)) + String(int(1000));
    case 'plus':
      return (value >= 0 ? '+' : '') + value.toFixed(int(6));
    case 'zeros':
      return (value < 0 ? '-' : '') + '000'.slice(int(3)) + Math.abs(value).toFixed(int(6));
    case 'short':
      return String(Math.round(value));
    default:
      return String(value);
  }
}
const MISSING = ['', '', 'NaN', 'nan', 'NAN', '-nan(ind)', '1.#QNAN', '-1.#IND00', ' '];
const BAD = ['abc1.5', 'inf', '-Infinity', '1e400', '1e-400', '1.2.3', '--1', '0x10', '1e', '12,5'];

function cellsOfRow(markers, styles, missingRate, delimiter, eol) {
  const cells = [];
  for (let m = 0; m < markers; m++) {
    const missing = random() < missingRate;
    for (let a = 0; a < 3; a++) {
      if (missing || random() < missingRate / 10) {
        cells.push(pick(MISSING));
        continue;
      }
      const value = (random() - 0.5) * Math.pow(10, int(7) - 2);
      let text = numberText(value, pick(styles));
      if (delimiter !== '\t' && random() < 0.05) text = pick([' ', '\t', '  ']) + text;
      if (random() < 0.05) text += pick(eol === '\r' ? [' ', '\t'] : [' ', '\t', '\r']);
      cells.push(text.replace(new RegExp(delimiter === '\t' ? '\t' : delimiter, 'g'), ''));
    }
  }
  return cells;
}

function oddFile(index) {
  const trc = index % 2 === 0;
  const markers = 1 + int(12);
  const frames = 5 + int(300);
  const eol = pick(['\n', '\n', '\r\n', '\r']);
  const delimiter = trc ? pick(['\t', '\t', '\t', ',']) : pick([',', ',', ';', '\t']);
  const styles = [pick(['fixed', 'exp', 'EXP', 'long', 'plus', 'zeros', 'short', 'plain'])];
  if (random() < 0.5) styles.push(pick(['fixed', 'exp', 'EXP', 'long', 'plus', 'zeros', 'short', 'plain']));
  const missingRate = pick([0, 0.02, 0.1, 0.3]);
  const rate = pick([60, 100, 120, 150, 240, 250]);
  const names = Array.from({ length: markers }, (_, m) => `M${m}_${pick(['A', 'B', 'knee', 'Épaule'])}`);
  const lines = [];
  if (trc) {
    const d = delimiter;
    lines.push(`PathFileType${d}4${d}(X/Y/Z)${d}odd${index}.trc`);
    lines.push(['DataRate', 'CameraRate', 'NumFrames', 'NumMarkers', 'Units', 'OrigDataRate', 'OrigDataStartFrame', 'OrigNumFrames'].join(d));
    lines.push([rate, rate, frames, markers, pick(['mm', 'm', 'cm']), rate, 1, frames].join(d));
    lines.push(['Frame#', 'Time', ...names.flatMap((n) => [n, '', ''])].join(d));
    lines.push(['', '', ...names.flatMap((_, m) => [`X${m + 1}`, `Y${m + 1}`, `Z${m + 1}`])].join(d));
    lines.push('');
  } else {
    lines.push(['Frame', 'Time', ...names.flatMap((n) => [`${n}_X`, `${n}_Y`, `${n}_Z`])].join(delimiter));
  }
  for (let f = 0; f < frames; f++) {
    const time = pick([(f / rate).toFixed(5), String(f / rate), (f / rate).toExponential(6)]);
    lines.push([String(f + 1), time, ...cellsOfRow(markers, styles, missingRate, delimiter, eol)].join(delimiter));
  }
  const bad = index % 5 === 4;
  if (bad) {
    const row = (trc ? 6 : 1) + int(frames);
    const cells = lines[row].split(delimiter);
    cells[int(cells.length)] = pick(BAD);
    lines[row] = cells.join(delimiter);
  }
  const text = lines.join(eol) + (random() < 0.8 ? eol : '');
  return { name: `odd${index}${bad ? '-bad' : ''}.${trc ? 'trc' : 'csv'}`, text };
}

function filesUnder(dir) {
  const out = [];
  for (const entry of readdirSync(dir)) {
    const path = join(dir, entry);
    if (statSync(path).isDirectory()) out.push(...filesUnder(path));
    else if (/\.(trc|csv|tsv|c3d)$/i.test(entry)) out.push(path);
  }
  return out.sort();
}

const work = args.keep || mkdtempSync(join(tmpdir(), 'gapless-text-equality-'));
mkdirSync(join(work, 'odd'), { recursive: true });
const inputs = existsSync(args.data) ? filesUnder(args.data) : [];
if (inputs.length === 0) console.error(`text-equality: no recordings under ${args.data}; only generated files`);
for (let i = 0; i < args.odd; i++) {
  const { name, text } = oddFile(i);
  const path = join(work, 'odd', name);
  writeFileSync(path, text);
  inputs.push(path);
}

// Runs one command in a build; returns everything it produced.
function run(build, side, label, argv, outputs) {
  const dir = join(work, label, side);
  mkdirSync(dir, { recursive: true });
  const resolved = argv.map((a) => (a.startsWith('@') ? join(dir, a.slice(1)) : a));
  const tool = resolved[0] === 'dump' ? join(build, 'bench', 'gapless_bench_text') : join(build, 'cli', 'gapless');
  for (const o of outputs) rmSync(join(dir, o), { force: true });
  const r = spawnSync(tool, resolved, { encoding: 'buffer', maxBuffer: 1 << 30 });
  const result = { status: r.status, stdout: r.stdout, stderr: r.stderr.toString().replaceAll(dir, '<out>') };
  for (const o of outputs) {
    const p = join(dir, o);
    result[o] = existsSync(p) ? readFileSync(p) : null;
  }
  return result;
}

function same(a, b) {
  for (const key of Object.keys(a)) {
    const x = a[key];
    const y = b[key];
    if (Buffer.isBuffer(x) || Buffer.isBuffer(y)) {
      if (!(Buffer.isBuffer(x) && Buffer.isBuffer(y) && x.equals(y))) return key;
    } else if (x !== y) {
      return key;
    }
  }
  return null;
}

let compared = 0;
let bytes = 0;
const differences = [];
const started = Date.now();
for (const file of inputs) {
  const ext = extname(file).toLowerCase();
  const label = relative(work, file).startsWith('odd') ? relative(work, file) : relative(args.data, file);
  const key = label.replace(/[^A-Za-z0-9._-]/g, '_');
  const commands = [
    ['dump', ['dump', file], []],
    ['info', ['info', file], []],
    ['info-json', ['info', file, '--json'], []],
    ['fill-pca', ['fill', file, '-o', `@out${ext}`, '--method', 'pca', '--no-validate', '--report', '@report.json'], [`out${ext}`, 'report.json']],
    ['fill-auto', ['fill', file, '-o', `@out${ext}`, '--report', '@report.json'], [`out${ext}`, 'report.json']],
  ];
  for (const target of ['.trc', '.csv']) {
    if (target !== ext) commands.push([`to${target}`, ['fill', file, '-o', `@out${target}`, '--method', 'pca', '--no-validate'], [`out${target}`]]);
  }
  for (const [name, argv, outputs] of commands) {
    const a = run(args.base, 'base', `${key}/${name}`, argv, outputs);
    const b = run(args.next, 'new', `${key}/${name}`, argv, outputs);
    compared++;
    for (const v of Object.values(b)) if (Buffer.isBuffer(v)) bytes += v.length;
    const diff = same(a, b) || same(b, a);
    if (diff) {
      differences.push(`${label} ${name}: ${diff} differs`);
      console.error(`text-equality: DIFFERENT ${label} ${name} (${diff})`);
    }
  }
}
const seconds = ((Date.now() - started) / 1000).toFixed(0);
console.log(
  `text-equality: ${inputs.length} files (${inputs.length - args.odd} recordings, ${args.odd} generated), ` +
    `${compared} command pairs, ${(bytes / 1e6).toFixed(1)} MB of output compared, ${differences.length} differences (${seconds} s)`,
);
if (!args.keep) rmSync(work, { recursive: true, force: true });
process.exit(differences.length ? 1 : 0);
