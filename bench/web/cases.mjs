// The speed cases shared by the WebAssembly benchmarks (Node and Chromium),
// built exactly as bench/bench_speed.cpp builds them so all three time the
// same input: case 1 is the balance TRC with LKNE blanked from frame
// floor(frames / 2) on; case 2 the raw C3D; case 3 the CSV that
// `gapless_bench_speed make-case3` writes.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { BALANCE_TRIAL, dataDir, deleteMarkerTail } from '../../scripts/web/data.mjs';

export const PCA_R2 = { method: 'pca', strategy: 'r2' };
export const AUTO = { method: 'auto' };

// id: the same key bench_speed --json prints. runs: timed fills (bench_speed
// uses 21, 21 / 4 and 3). warmup: untimed fills first, in wasm only: V8
// compiles wasm with its baseline compiler and tiers hot functions up while
// they run, which took Chromium ~10 fills of case 2 (the first, cold fill is
// reported separately). None for case 3, whose fill request takes ~30 s.
export const CASES = [
  {
    case: '1',
    name: 'balance (Federolf 2013), LKNE deleted for the last 50 %',
    file: 'balance-LKNE-deleted.trc',
    methods: [{ id: '1-pca-r2', method: 'pca R2', options: PCA_R2, runs: 21, warmup: 5 }],
  },
  {
    case: '2',
    name: 'kineticstoolkit/sprintbasket.c3d',
    file: 'sprintbasket.c3d',
    methods: [
      { id: '2-pca-r2', method: 'pca R2', options: PCA_R2, runs: 21, warmup: 5 },
      { id: '2-auto', method: 'auto', options: AUTO, runs: 5, warmup: 2 },
    ],
  },
  {
    case: '3',
    name: '120 000 frames x 60 markers, 30 with gaps',
    file: 'case3.csv',
    methods: [{ id: '3-pca-r2', method: 'pca R2', options: PCA_R2, runs: 3, warmup: 0 }],
  },
];

export function requireData() {
  const data = dataDir();
  if (!data) throw new Error('bench: no data directory: set GAPLESS_DATA or provide ../shared/data');
  return data;
}

// -> Uint8Array of the case's input file. `case3Path` is the make-case3 CSV.
export function caseBytes(c, { case3Path } = {}) {
  const data = requireData();
  if (c.case === '1') {
    const text = readFileSync(join(data, BALANCE_TRIAL), 'utf8');
    return new TextEncoder().encode(deleteMarkerTail(text, 'LKNE', 0.5).text);
  }
  if (c.case === '2') return readFileSync(join(data, 'kineticstoolkit', 'sprintbasket.c3d'));
  if (!case3Path) throw new Error('bench: case 3 needs the CSV from `gapless_bench_speed make-case3 OUT.csv`');
  return readFileSync(case3Path);
}

export function median(values) {
  const s = [...values].sort((a, b) => a - b);
  return s[Math.floor(s.length / 2)];
}

// Shared command-line parsing: --cases 1,2,3 --case3 F.csv --runs-scale X --out F.json
export function parseArgs(argv) {
  const args = { cases: ['1', '2', '3'], case3: null, runsScale: 1, out: null, wasmDir: null };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    const next = () => {
      if (i + 1 >= argv.length) throw new Error(`bench: ${a} needs a value`);
      return argv[++i];
    };
    if (a === '--cases') args.cases = next().split(',');
    else if (a === '--case3') args.case3 = next();
    else if (a === '--runs-scale') args.runsScale = Number(next());
    else if (a === '--out') args.out = next();
    else if (a === '--wasm-dir') args.wasmDir = next();
    else if (a === '--dist') args.dist = next();
    else if (a === '--wasm') args.wasm = next();
    else throw new Error(`bench: unknown argument ${a}`);
  }
  return args;
}

export const scaledRuns = (runs, scale) => Math.max(1, Math.round(runs * scale));
