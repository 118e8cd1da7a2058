// Text speed of the wasm module in Node 20: parse (read_trial, the core's
// parseMs inside wasm) and write (write_trial of a filled trial, the core's
// writeMs) in MB/s, on the balance trial (federolf2013) and, with --big, the
// 120 000-frame CSV of `gapless_bench_speed make-case3`. The counterpart of
// the native bench/bench_text.cpp (docs/speed.md, "Reading and writing text").
//
//   node bench/web/bench-text-wasm.mjs [--wasm-dir DIR] [--big F.csv] [--runs N]
//
// DIR holds gapless.mjs and gapless.wasm (default web/generated). Prints a
// markdown table: best and median of N runs (default 9; 3 for --big), after
// two untimed warm-up runs (V8 tiers wasm up while it runs).
import { readFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { createEngine } from '../../web/src/worker/engine.js';
import { BALANCE_TRIAL, dataDir, deleteMarkerTail, repoRoot } from '../../scripts/web/data.mjs';

const args = { wasmDir: join(repoRoot, 'web', 'generated'), big: null, runs: 9 };
for (let i = 2; i < process.argv.length; i++) {
  const a = process.argv[i];
  if (a === '--wasm-dir') args.wasmDir = process.argv[++i];
  else if (a === '--big') args.big = process.argv[++i];
  else if (a === '--runs') args.runs = Number(process.argv[++i]);
  else {
    console.error(`bench-text-wasm: unknown argument ${a}`);
    process.exit(2);
  }
}

const dir = resolve(args.wasmDir);
const { default: createGapless } = await import(pathToFileURL(join(dir, 'gapless.mjs')).href);
const module = await createGapless({ wasmBinary: readFileSync(join(dir, 'gapless.wasm')) });
const engine = createEngine(module);

const stats = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return { best: s[0], median: s[Math.floor(s.length / 2)] };
};

function bench(name, bytes, runs) {
  const rows = [];
  const parse = [];
  for (let i = 0; i < runs + 2; i++) {
    const t = engine.open(bytes);
    if (i >= 2) parse.push(t.parseMs);
    engine.close(t.handle);
  }
  rows.push([name, 'parse', bytes.length, stats(parse)]);
  // A fill that costs little (linear interpolation) and leaves filled cells
  // to format: the write is of the filled trial, as after any fill.
  const t = engine.open(bytes);
  const write = [];
  let outBytes = 0;
  for (let i = 0; i < runs + 2; i++) {
    const r = engine.fillOpened(t.handle, { method: 'linear', validate: false });
    if (i >= 2) write.push(r.timings.writeMs);
    outBytes = r.output.length;
  }
  engine.close(t.handle);
  rows.push([name, 'write (filled, linear)', outBytes, stats(write)]);
  return rows;
}

const data = dataDir();
if (!data) {
  console.error('bench-text-wasm: no recordings ($GAPLESS_DATA or ../shared/data)');
  process.exit(1);
}
const balance = readFileSync(join(data, BALANCE_TRIAL), 'utf8');
const rows = [
  ...bench('balance.trc, LKNE deleted for its last 50 %', new TextEncoder().encode(deleteMarkerTail(balance, 'LKNE', 0.5).text), args.runs),
];
if (args.big) rows.push(...bench('big.csv', readFileSync(args.big), Math.min(args.runs, 3)));
console.log(`wasm: ${dir}/gapless.wasm, Node ${process.version}`);
console.log('| file | what | MB | best ms | median ms | MB/s (best) |\n|---|---|---|---|---|---|');
for (const [file, what, n, s] of rows)
  console.log(`| ${file} | ${what} | ${(n / 1e6).toFixed(1)} | ${s.best.toFixed(2)} | ${s.median.toFixed(2)} | ${(n / 1e6 / (s.best / 1000)).toFixed(0)} |`);
