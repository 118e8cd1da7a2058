// The built wasm module in Node 20 (given its bytes as wasmBinary): parsing
// real recordings, errors as JS Errors, and the paper's balance trial filled
// with the same values as the native CLI.
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, readdirSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import { createEngine, outputText } from '../../web/src/worker/engine.js';
import { zerosTrc } from '../e2e/synthetic.js';
import {
  BALANCE_MARKER,
  BALANCE_TRIAL,
  CSV_TRIAL,
  GAPPY_TRIAL,
  cliPath,
  compareTables,
  compareTextCells,
  dataDir,
  deleteMarkerTail,
  imposePattern,
  repoRoot,
  numericRows,
  reportDifferences,
} from '../../scripts/web/data.mjs';

const generated = join(repoRoot, 'web', 'generated');

const wasmPath = join(generated, 'gapless.wasm');
const data = dataDir();
const cli = cliPath();
const withData = data ? it : it.skip;
if (!data) console.warn('wasm.test: SKIPPING the tests on real recordings: set GAPLESS_DATA or provide ../shared/data');

// One suite, two builds (as sql.js does): the release module the page
// uses, and a debug link of the same objects with runtime assertions on.
const BUILDS = [
  { name: 'release', mjs: 'gapless.mjs', wasm: 'gapless.wasm', release: true },
  { name: 'debug', mjs: 'gapless-debug.mjs', wasm: 'gapless-debug.wasm', release: false },
];

describe.each(BUILDS)('$name build', (build) => {
  let engine;
  let module;

  beforeAll(async () => {
    const wasmFile = join(generated, build.wasm);
    if (!existsSync(wasmFile))
      throw new Error(`web/generated/${build.wasm} is missing: run \`npm run build:wasm\` first`);
    const { default: createGapless } = await import(pathToFileURL(join(generated, build.mjs)).href);
    module = await createGapless({ wasmBinary: readFileSync(wasmFile) });
    engine = createEngine(module);
  });

  describe('wasm module: basics', () => {
    (build.release ? it : it.skip)('is within the size budget (wasm <= 600 KB)', () => {
      const size = statSync(wasmPath).size;
      console.log(`wasm.test: gapless.wasm is ${(size / 1024).toFixed(1)} KiB`);
      expect(size).toBeLessThanOrEqual(600 * 1024);
    });

    it('loads and reports a version', () => {
      expect(engine.version()).toMatch(/^\d+\.\d+\.\d+/);
    });

    it("turns reader errors into Errors with the core's message", () => {
      expect(() => engine.parse('not a trial at all\n1,2\n')).toThrow(Error);
      try {
        engine.parse(new Uint8Array([0x89, 0x50, 0x4e, 0x47, 0, 0, 0]));
      } catch (e) {
        expect(e.name).toBe('GaplessError');
        expect(e.message.length).toBeGreaterThan(5);
        expect(typeof e.message).toBe('string');
      }
    });

    it('rejects bad options with a message, not a crash', () => {
      const trc =
        'PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n100\t100\t2\t1\tmm\nFrame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n1\t0\t1\t2\t3\n2\t0.01\t1\t2\t3\n';
      expect(engine.parse(trc).markers).toEqual(['A']);
      expect(() => engine.fill(trc, { method: 'magic' })).toThrow(/unknown method 'magic'/);
    });

    it('survives many errors in a row with a stable heap', () => {
      const before = module.HEAP8 ? module.HEAP8.length : 0;
      for (let i = 0; i < 5000; i++) expect(() => engine.parse(`garbage ${i}`)).toThrow();
      const after = module.HEAP8 ? module.HEAP8.length : 0;
      expect(after).toBe(before);
      expect(engine.version()).toMatch(/\d/);
    });

    it('returns owned copies (they survive later calls and memory growth)', () => {
      const trc =
        'PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n100\t100\t2\t1\tmm\nFrame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n1\t0\t1\t2\t3\n2\t0.01\t\t\t\n';
      const t = engine.parse(trc);
      expect(t.xyz).toBeInstanceOf(Float64Array);
      // a large parse forces growth; the first copy must not change
      expect(() => engine.parse('PathFileType' + 'x'.repeat(1 << 24))).toThrow();
      expect(Array.from(t.xyz.slice(0, 3))).toEqual([1, 2, 3]);
      expect(Number.isNaN(t.xyz[3])).toBe(true);
      expect(t.gaps).toEqual([{ marker: 0, start: 1, end: 1, length: 1, atStart: false, atEnd: true }]);
    });
  });

  // The page's "0, 0, 0 is a gap" is the CLI's --zeros-missing: the same
  // gaps, and the same file written, byte for byte.
  describe('wasm module: reading 0, 0, 0 as gaps', () => {
    const text = zerosTrc();
    it('reads exact zeros as positions by default, and as gaps when asked', () => {
      const plain = engine.parse(text);
      expect(plain.gaps).toEqual([]);
      expect(plain.warnings.join(' ')).toMatch(/exactly 0, 0, 0 in .*--zeros-missing/);
      const asGaps = engine.parse(text, { zerosMissing: true });
      expect(asGaps.gaps.map(({ marker, start, end }) => [marker, start, end])).toEqual([
        [1, 60, 89],
        [3, 150, 159],
      ]);
      const opened = engine.open(text, { zerosMissing: true });
      expect(opened.gaps).toEqual(asGaps.gaps);
      engine.close(opened.handle);
      // other values of the option are the default
      expect(engine.parse(text, { zerosMissing: 'yes' }).gaps).toEqual([]);
    });

    it('fills them as the native CLI does with --zeros-missing', () => {
      const opened = engine.open(text, { zerosMissing: true });
      const result = engine.fillOpened(opened.handle, { method: 'linear' });
      engine.close(opened.handle);
      expect(result.report.filledCount).toBe(2);
      const direct = engine.fill(text, { method: 'linear' }, null, { read: { zerosMissing: true } });
      expect(outputText(direct)).toBe(outputText(result));
      if (!cli) return console.warn('wasm.test: SKIPPING --zeros-missing vs CLI: no native CLI');
      const dir = mkdtempSync(join(tmpdir(), 'gapless-zeros-'));
      writeFileSync(join(dir, 'in.trc'), text);
      execFileSync(
        cli,
        ['fill', join(dir, 'in.trc'), '-o', join(dir, 'out.trc'), '--method', 'linear', '--zeros-missing'],
        {
          stdio: 'pipe',
        },
      );
      const cliText = readFileSync(join(dir, 'out.trc'), 'utf8');
      expect(outputText(result)).toBe(cliText);
      // and without the option, nothing to fill: the file as it was
      const plain = engine.fill(text, { method: 'linear' });
      expect(outputText(plain)).toBe(text);
    });
  });

  describe('wasm module: real recordings', () => {
    withData("reads the trials of ../shared/data with the README's counts", () => {
      const expectCounts = [
        ['opensim-core/dataWithBlanksForMissingMarkers.trc', 40, 464, 40],
        ['opensim-core/std_walking2_markers.trc', 44, 126, 88],
        ['pyomeca/markers.csv', 51, 580, 34],
        [BALANCE_TRIAL, 37, 4300, 0],
      ];
      for (const [file, markers, frames, gaps] of expectCounts) {
        const t = engine.parse(readFileSync(join(data, file)));
        expect([file, t.markers.length, t.numFrames, t.gaps.length]).toEqual([file, markers, frames, gaps]);
      }
    });

    withData("fills the paper's balance trial (one marker deleted for its last 50 %) like the native CLI", () => {
      const { text, keep } = deleteMarkerTail(readFileSync(join(data, BALANCE_TRIAL), 'utf8'), BALANCE_MARKER, 0.5);
      const progress = [];
      const t0 = performance.now();
      // PCA without self-validation, as the CLI is told below
      const result = engine.fill(text, { method: 'pca', validate: false }, (done, total, marker) =>
        progress.push([done, total, marker]),
      );
      const wasmMs = performance.now() - t0;
      // its one step (on a slow machine a heartbeat may repeat an update, or
      // say it is checking the trial before the first: core gapless/progress.h)
      const steps = progress.filter(([done, total], i) => {
        if (done === 0 && total === 1) return false;
        const prev = progress[i - 1];
        return !prev || prev[0] !== done || prev[1] !== total;
      });
      expect(steps).toEqual([[1, 1, BALANCE_MARKER]]);
      expect(result.report.filledCount).toBe(1);
      expect(result.report.gaps[0]).toMatchObject({ start: keep, end: 4299, filled: true });
      expect(result.xyz.every((v) => Number.isFinite(v))).toBe(true);
      // measured samples are untouched
      const original = engine.parse(text);
      let changed = 0;
      for (let k = 0; k < original.xyz.length; k++) {
        if (Number.isFinite(original.xyz[k]) && !Object.is(result.xyz[k], original.xyz[k])) changed++;
      }
      expect(changed).toBe(0);
      if (!cli) {
        console.warn(
          'wasm.test: SKIPPING the comparison with the native CLI: set GAPLESS_CLI or build build/cli/gapless',
        );
        return;
      }
      const dir = mkdtempSync(join(tmpdir(), 'gapless-wasm-'));
      const input = join(dir, 'balance_gap.trc');
      const output = join(dir, 'balance_cli.trc');
      writeFileSync(input, text);
      const c0 = performance.now();
      execFileSync(cli, ['fill', input, '-o', output, '--method', 'pca', '--no-validate'], { stdio: 'pipe' });
      const cliMs = performance.now() - c0;
      const cliText = readFileSync(output, 'utf8');
      const cmp = compareTables(numericRows(outputText(result)), numericRows(cliText));
      console.log(
        `wasm.test (${build.name}): balance trial fill: wasm ${wasmMs.toFixed(0)} ms in Node (parse ${result.timings.parseMs.toFixed(0)}, fill ${result.timings.fillMs.toFixed(0)}, write ${result.timings.writeMs.toFixed(0)}), native CLI ${cliMs.toFixed(0)} ms; max |diff| ${cmp.maxDiff}; identical text: ${outputText(result) === cliText}`,
      );
      expect(cmp.shapeMismatch).toBe(false);
      expect(cmp.nanMismatch).toBe(0);
      expect(cmp.maxDiff).toBeLessThanOrEqual(1e-9);
      // The filled values themselves (full precision, before text rounding),
      // read back through the CLI's file where the text allows: the output
      // texts agree, and the wasm's own numbers round to them.
      const cliTrial = engine.parse(cliText);
      let maxFilled = 0;
      for (let k = 0; k < result.xyz.length; k++)
        maxFilled = Math.max(maxFilled, Math.abs(result.xyz[k] - cliTrial.xyz[k]));
      expect(maxFilled).toBeLessThanOrEqual(0.5e-5 + 1e-9); // written with 5 decimals
    });

    withData('auto (self-validated choice per gap) fills like the native CLI', () => {
      // Needs the same simulated-gap positions natively and in wasm:
      // core/validate.cpp must not use std::uniform_int_distribution (its
      // algorithm differs between libstdc++ and libc++).
      if (!cli) return console.warn('wasm.test: SKIPPING auto vs CLI: no native CLI');
      const text = readFileSync(join(data, CSV_TRIAL));
      const result = engine.fill(text, { method: 'auto' });
      const dir = mkdtempSync(join(tmpdir(), 'gapless-auto-'));
      writeFileSync(join(dir, 'in.csv'), text);
      spawnSync(cli, ['fill', join(dir, 'in.csv'), '-o', join(dir, 'out.csv'), '--method', 'auto'], { stdio: 'pipe' });
      const cmp = compareTables(
        numericRows(outputText(result)),
        numericRows(readFileSync(join(dir, 'out.csv'), 'utf8')),
      );
      expect(cmp.nanMismatch).toBe(0);
      expect(cmp.maxDiff).toBeLessThanOrEqual(1e-9);
    });

    // Issue 12: page = CLI on every file of the data with auto (the release
    // build, which the page runs; the e2e batch test checks the page itself).
    // The same C++ writes both reports: the module's reportJson equals the
    // CLI's --report as parsed JSON, but for the names and the time.
    (build.release ? withData : it.skip)(
      "auto on every file of the data: the same file and the same report (the core's JSON) as the native CLI",
      () => {
        if (!cli) return console.warn('wasm.test: SKIPPING auto vs CLI on every file: no native CLI');
        const files = [];
        const walk = (d) => {
          for (const e of readdirSync(d, { withFileTypes: true })) {
            if (e.isDirectory()) walk(join(d, e.name));
            else if (/\.(trc|csv|c3d)$/i.test(e.name)) files.push(join(d, e.name));
          }
        };
        walk(data);
        files.sort();
        expect(files.length).toBeGreaterThanOrEqual(20);
        const dir = mkdtempSync(join(tmpdir(), 'gapless-auto-all-'));
        const differ = [];
        for (const [i, path] of files.entries()) {
          const bytes = readFileSync(path);
          const name = path.slice(data.length + 1);
          const result = engine.fill(bytes, { method: 'auto' }, null, { file: name });
          const input = join(dir, `${i}-${path.split('/').pop()}`);
          writeFileSync(input, bytes);
          const out = `${input}.out.${result.extension}`;
          const report = `${input}.json`;
          const r = spawnSync(cli, ['fill', input, '-o', out, '--method', 'auto', '--report', report], {
            stdio: 'pipe',
          });
          expect([0, 3], `${name}: ${r.stderr}`).toContain(r.status);
          const ref = readFileSync(out);
          // byte for byte (the cells compared when not, to say how they differ)
          if (!Buffer.from(result.output).equals(ref))
            differ.push([
              name,
              'file',
              result.extension === 'c3d' ? 'bytes' : compareTextCells(outputText(result), ref.toString('utf8')),
            ]);
          const diff = reportDifferences(JSON.parse(result.reportJson), JSON.parse(readFileSync(report, 'utf8')));
          if (diff.length) differ.push([name, 'report', diff]);
        }
        // every file, listed together when some differ
        expect(differ).toEqual([]);
      },
      600000,
    );

    // Issue 12: page = CLI on the transplant benchmark's kind of input too:
    // real occlusion patterns of six recordings (the heaviest in the data)
    // imposed on three gap-free trials, two seeds each. These are the trials
    // whose ill-conditioned solves once made the two builds disagree by
    // hundreds of mm. One test per pattern, yielding between trials, so that
    // no test holds the worker for minutes.
    const IMPOSED_TARGETS = [
      'federolf2013/OneLegBalancing_18seconds_noGaps.trc',
      'opensim-core/constraintTest.trc',
      'btk/SprintMotion.trc',
    ];
    const IMPOSED_PATTERNS = [
      'opensim-core/walking2.c3d',
      'kineticstoolkit/sprintbasket.c3d',
      'kineticstoolkit/racing_full.c3d',
      'opensim-core/dataWithBlanksForMissingMarkers.trc',
      'btk/Gait.trc',
      'opensim-core/std_walking2_markers.trc',
    ];
    (build.release ? withData : it.skip).each(IMPOSED_PATTERNS)(
      'auto on the occlusion of %s imposed on gap-free trials: the same file and the same report as the native CLI',
      async (pattern) => {
        if (!cli) return console.warn('wasm.test: SKIPPING auto vs CLI on imposed patterns: no native CLI');
        const info = JSON.parse(
          execFileSync(cli, ['info', join(data, pattern), '--json'], { stdio: 'pipe', maxBuffer: 1 << 28 }).toString(),
        );
        const dir = mkdtempSync(join(tmpdir(), 'gapless-imposed-'));
        const differ = [];
        let filled = 0;
        for (const t of IMPOSED_TARGETS) {
          const text = readFileSync(join(data, t), 'utf8');
          for (const seed of [1, 2]) {
            const { text: imposed, punched } = imposePattern(text, info, seed);
            expect(punched, `${t} + ${pattern}`).toBeGreaterThan(1000);
            const name = `${t.split('/').pop()}+${pattern.split('/').pop()}+${seed}.trc`;
            const input = join(dir, name);
            writeFileSync(input, imposed);
            const result = engine.fill(Buffer.from(imposed), { method: 'auto' }, null, { file: name });
            const out = `${input}.out.trc`;
            const report = `${input}.json`;
            const r = spawnSync(cli, ['fill', input, '-o', out, '--method', 'auto', '--report', report], {
              stdio: 'pipe',
            });
            expect([0, 3], `${name}: ${r.stderr}`).toContain(r.status);
            const cliText = readFileSync(out, 'utf8');
            if (outputText(result) !== cliText)
              differ.push([name, 'file', compareTextCells(outputText(result), cliText)]);
            const diff = reportDifferences(JSON.parse(result.reportJson), JSON.parse(readFileSync(report, 'utf8')));
            if (diff.length) differ.push([name, 'report', diff]);
            filled += result.report.gaps.filter((g) => g.filled).length;
            await new Promise((resolve) => setImmediate(resolve));
          }
        }
        expect(filled).toBeGreaterThan(10); // auto filled real work in them
        expect(differ).toEqual([]);
      },
      600000,
    );

    withData('a review: keep, reject and choose on a fill that kept its alternatives', () => {
      const text = readFileSync(join(data, CSV_TRIAL));
      const opened = engine.open(text);
      // without alternatives there is nothing to review
      engine.fillOpened(opened.handle, { method: 'auto' }, null, { file: 'markers.csv' });
      expect(() => engine.review(opened.handle, [{ gap: 0, action: 'reject' }])).toThrow(/alternatives/);
      const filled = engine.fillOpened(opened.handle, { method: 'auto' }, null, {
        file: 'markers.csv',
        alternatives: true,
      });
      const gap = filled.report.gaps.findIndex((g) => g.filled && g.alternatives.length >= 2);
      expect(gap).toBeGreaterThanOrEqual(0);
      const g = filled.report.gaps[gap];
      expect(g.alternatives.map((a) => a.method)).toContain(g.method);
      expect(g.decidedBy).toBe('auto');
      // keep changes nothing
      const kept = engine.review(opened.handle, [{ gap, action: 'keep' }], { file: 'markers.csv' });
      expect(outputText(kept)).toBe(outputText(filled));
      // reject: the gap is a gap again, the report says who and why
      const rejected = engine.review(opened.handle, [{ gap, action: 'reject', why: 'marker swap' }], {
        file: 'markers.csv',
        output: 'markers_filled.csv',
      });
      const json = JSON.parse(rejected.reportJson);
      expect(json.output).toBe('markers_filled.csv');
      expect(json.gaps[gap]).toMatchObject({
        decided_by: 'user',
        decision: 'rejected',
        decision_why: 'marker swap',
        status: 'not filled: rejected by the user: marker swap',
      });
      expect(json.filled).toBe(filled.report.filledCount - 1);
      expect(rejected.report.gaps[gap]).toMatchObject({ filled: false, decidedBy: 'user', decision: 'rejected' });
      const m = engine.parse(text).markers.length;
      expect(Number.isNaN(rejected.xyz[(g.start * m + g.marker) * 3])).toBe(true);
      expect(rejected.summaryLine.startsWith('"markers.csv",')).toBe(true);
      // choose another candidate: its samples are written
      const other = g.alternatives.find((a) => a.method !== g.method);
      const chosen = engine.review(opened.handle, [{ gap, action: 'choose', method: other.method }]);
      expect(chosen.report.gaps[gap]).toMatchObject({ filled: true, method: other.method, decision: 'chosen' });
      expect(Array.from(chosen.xyz.subarray((g.start * m + g.marker) * 3, (g.start * m + g.marker) * 3 + 3))).toEqual(
        Array.from(other.xyz.subarray(0, 3)),
      );
      expect(() => engine.review(opened.handle, [{ gap, action: 'explode' }])).toThrow(/unknown action "explode"/);
      engine.close(opened.handle);
    });

    it("summary.csv: the core's header, and a line for a file that was not filled", () => {
      expect(engine.summaryHeader()).toBe(
        'file,markers,frames,gaps,filled,not_filled,expected_error_mm,units,status,filled_ranges,error\n',
      );
      expect(engine.summaryLine({ file: 'a "b".trc', status: 'failed', error: 'line 3: bad' })).toBe(
        '"a ""b"".trc",,,,,,,,failed,"","line 3: bad"\n',
      );
      expect(engine.summaryLine({ file: 'c.trc', status: 'cancelled' })).toBe('"c.trc",,,,,,,,cancelled,"",""\n');
    });

    withData('open once, fill many times: the same output as the one-call fill, the kept trial unchanged', () => {
      const text = readFileSync(join(data, CSV_TRIAL));
      const opened = engine.open(text);
      expect(opened.handle).toBeGreaterThan(0);
      expect(opened.gaps.length).toBe(34);
      const once = engine.fill(text, {});
      const a = engine.fillOpened(opened.handle, {});
      const b = engine.fillOpened(opened.handle, { method: 'linear' });
      const c = engine.fillOpened(opened.handle, {});
      expect(outputText(a)).toBe(outputText(once));
      expect(outputText(c)).toBe(outputText(a));
      expect(b.report.gaps.every((g) => g.method === 'linear')).toBe(true);
      expect(engine.close(opened.handle)).toBe(true);
      expect(() => engine.fillOpened(opened.handle, {})).toThrow(/no open trial/);
      expect(engine.close(opened.handle)).toBe(false);
    });

    withData('the single-file build (wasm embedded) gives the same output', async () => {
      const { default: createSingle } = await import('../../web/generated/gapless-single.mjs');
      const single = createEngine(await createSingle({}));
      const text = readFileSync(join(data, GAPPY_TRIAL));
      const a = engine.fill(text, { method: 'pca', strategy: 'r1' });
      const b = single.fill(text, { method: 'pca', strategy: 'r1' });
      expect(outputText(b)).toBe(outputText(a));
      expect(b.report).toEqual(a.report);
    });

    withData('every method runs on a trial with real gaps', () => {
      const text = readFileSync(join(data, GAPPY_TRIAL));
      const markers = engine.parse(text).markers;
      for (const options of [
        { method: 'pca', strategy: 'r2' },
        { method: 'pca', strategy: 'r1' },
        { method: 'linear' },
        { method: 'spline' },
        { method: 'pca2013', near: markers.slice(0, 2), second: markers.slice(2, 4) },
      ]) {
        const r = engine.fill(text, options);
        expect(r.report.gaps.length, JSON.stringify(options)).toBe(40);
        expect(r.output).toBeInstanceOf(Uint8Array);
        expect(r.output.length).toBeGreaterThan(1000);
      }
      expect(() => engine.fill(text, { method: 'pca2013', near: ['NOPE'] })).toThrow(/NOPE/);
    });
  });
});
