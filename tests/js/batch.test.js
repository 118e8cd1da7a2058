// The batch's pure parts: the pool over fake clients (one of them failing),
// status texts, summary.csv (the core's lines), zip entry names and the zip itself (unpacked
// again with fflate), a dropped folder's walk, and the charts' display-only
// decimation.
import { unzipSync, strFromU8 } from 'fflate';
import { describe, expect, it } from 'vitest';
import { createEntries, poolSize, requeue, runBatch, statusText } from '../../web/src/page/batch.js';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { batchFiles, summaryRows, zipFiles } from '../../web/src/page/downloads.js';
import { summaryCsv } from '../../web/src/worker/handler.js';
import { createEngine } from '../../web/src/worker/engine.js';
import { csvCells, summaryExpectedMm, summaryRecord } from '../../web/src/shared/summary.js';
import { repoRoot } from '../../scripts/web/data.mjs';
import { filesFromEntries, readFileBytes } from '../../web/src/page/files.js';
import { decimateColumns, markerSeries, timeAxis } from '../../web/src/shared/chart-data.js';
import { isMarkerFileName } from '../../web/src/shared/filetype.js';
import { filledName, reportName, uniqueStems } from '../../web/src/shared/names.js';

const text = (s) => new TextEncoder().encode(s);

// The wasm module the page ships, in Node: the core's own summary lines.
let engine = null;
async function moduleEngine() {
  if (!engine) {
    const generated = join(repoRoot, 'web', 'generated');
    const { default: createGapless } = await import(pathToFileURL(join(generated, 'gapless.mjs')).href);
    engine = createEngine(await createGapless({ wasmBinary: readFileSync(join(generated, 'gapless.wasm')) }));
  }
  return engine;
}

class Cancelled extends Error {
  constructor() {
    super('cancelled');
    this.name = 'CancelledError';
  }
}

const SUMMARY_HEADER =
  'file,markers,frames,gaps,filled,not_filled,expected_error_mm,units,status,filled_ranges,error\n';

// A stand-in for GaplessClient. Each request settles when the test's
// scheduler says so (a macrotask later, in an order the test controls), so
// several lanes are really in flight together. Files whose text starts with
// "bad" fail to open, as the core's reader would.
function fakeClients({ delay = () => 0 } = {}) {
  const log = { created: 0, disposed: 0, active: 0, maxActive: 0, opened: [], clients: [], contexts: [] };
  const settle = (fn, ms) => new Promise((resolve, reject) => setTimeout(() => fn(resolve, reject), ms));
  function createClient(lane) {
    log.created++;
    const pending = new Set();
    const client = {
      lane,
      disposed: false,
      track(p) {
        return new Promise((resolve, reject) => {
          const entry = { reject };
          pending.add(entry);
          p.then(resolve, reject).finally(() => pending.delete(entry));
        });
      },
      open(name, bytes, read) {
        if (client.disposed) return new Promise(() => {}); // a terminated worker never answers
        log.active++;
        log.maxActive = Math.max(log.maxActive, log.active);
        log.opened.push({ name, lane, read });
        const body = new TextDecoder().decode(bytes);
        return client
          .track(
            settle(
              (ok, fail) => {
                if (body.startsWith('bad')) fail(new Error('line 1: not a marker file header'));
                else
                  ok({
                    trial: {
                      markers: ['A', 'B', 'C'],
                      numFrames: body.length,
                      rate: 100,
                      units: 'mm',
                      format: name.endsWith('.csv') ? 'csv' : 'trc',
                      extension: name.endsWith('.csv') ? 'csv' : 'trc',
                      frameNumbers: new Float64Array(body.length).map((_, i) => i + 1),
                      gaps: [
                        { marker: 0, start: 1, end: 2, length: 2 },
                        { marker: 2, start: 0, end: 0, length: 1 },
                      ],
                      xyz: new Float64Array(9 * body.length),
                    },
                  });
                client.opened = { name, frames: body.length, extension: name.endsWith('.csv') ? 'csv' : 'trc' };
              },
              delay(name, 'open'),
            ),
          )
          .catch((e) => {
            log.active--;
            throw e;
          });
      },
      // The core's report and summary line (their shape; the real ones are
      // checked in wasm.test.js), named by the context.
      fill(options, onProgress, context = {}) {
        log.contexts.push(context);
        const { frames, extension } = client.opened;
        onProgress({ done: 1, total: 2, marker: 'A' });
        return client
          .track(
            settle(
              (ok) => {
                onProgress({ done: 2, total: 2, marker: 'C' });
                ok({
                  report: {
                    gaps: [
                      {
                        marker: 0,
                        start: 1,
                        end: 2,
                        method: 'pca',
                        filled: true,
                        expected: [
                          { method: 'pca', meanError: 2, maxError: 3, simulated: 2, length: 2 },
                          { method: 'spline', meanError: 1, maxError: 1, simulated: 2, length: 2 },
                        ],
                      },
                      {
                        marker: 2,
                        start: 0,
                        end: 0,
                        method: 'spline',
                        filled: false,
                        reason: 'needs data on both sides',
                      },
                    ],
                    warnings: [],
                    filledCount: 1,
                    unfilledCount: 1,
                  },
                  reportJson: JSON.stringify({
                    tool: 'gapless',
                    file: context.file,
                    output: context.output,
                    filled: 1,
                    not_filled: 1,
                    gaps: [
                      { marker: 'A', start: 1, end: 2, first_frame: 2, last_frame: 3, status: 'filled' },
                      {
                        marker: 'C',
                        start: 0,
                        end: 0,
                        first_frame: 1,
                        last_frame: 1,
                        status: 'not filled: needs data on both sides',
                      },
                    ],
                  }),
                  summaryLine: `"${context.file}",3,${frames},2,1,1,2,mm,done,"A 2-3",""\n`,
                  summaryHeader: SUMMARY_HEADER,
                  outputBytes: text(`filled with ${options.method}`),
                  extension,
                  fillMs: 10,
                });
              },
              delay('', 'fill'),
            ),
          )
          .finally(() => log.active--);
      },
      dispose() {
        if (client.disposed) throw new Error('disposed twice');
        client.disposed = true;
        log.disposed++;
        for (const p of pending) p.reject(new Cancelled());
      },
    };
    log.clients.push(client);
    return client;
  }
  return { createClient, log };
}

function inputs(n, { bad = [] } = {}) {
  return Array.from({ length: n }, (_, i) => ({
    name: `t${i}.trc`,
    bytes: text(bad.includes(i) ? 'bad header' : `trial number ${i}`),
  }));
}

describe('pool size', () => {
  it('is hardwareConcurrency − 1, at least 1', () => {
    expect(poolSize(8)).toBe(7);
    expect(poolSize(2)).toBe(1);
    expect(poolSize(1)).toBe(1);
    expect(poolSize(undefined)).toBe(1);
  });
});

describe('runBatch', () => {
  it('works the queue with at most `workers` files in flight, a failing file failing alone', async () => {
    // Uneven durations, so lanes finish out of order.
    const { createClient, log } = fakeClients({ delay: (name) => (name === 't1.trc' ? 30 : 3) });
    const entries = createEntries(inputs(9, { bad: [4] }));
    const seen = [];
    let clock = 0;
    const summary = await runBatch(entries, {
      createClient,
      workers: 3,
      options: { method: 'pca' },
      onUpdate: (e) => seen.push(`${e.name} ${statusText(e)}`),
      now: () => (clock += 1),
    });
    expect(log.maxActive).toBe(3);
    // every file opened once, in queue order
    expect(log.opened.map((o) => o.name)).toEqual(entries.map((e) => e.name));
    // the slow t1 kept lane 1 busy: the other lanes took the files meanwhile
    expect(log.opened.filter((o) => o.lane === 1).map((o) => o.name)).toEqual(['t1.trc']);
    expect(entries.map((e) => e.status)).toEqual([
      'done',
      'done',
      'done',
      'done',
      'failed',
      'done',
      'done',
      'done',
      'done',
    ]);
    expect(statusText(entries[4])).toBe('failed: line 1: not a marker file header');
    expect(statusText(entries[0])).toBe('done: 1 of 2 gaps filled');
    // the failed file's client was replaced: one extra client, all disposed
    expect(log.created).toBe(4);
    expect(log.disposed).toBe(4);
    expect(log.clients.every((c) => c.disposed)).toBe(true);
    expect(seen).toContain('t3.trc filling 1/2');
    expect(seen).toContain('t3.trc filling 2/2');
    expect(seen.indexOf('t0.trc filling')).toBeLessThan(seen.indexOf('t0.trc done: 1 of 2 gaps filled'));
    expect(summary).toMatchObject({ workers: 3, done: 8, failed: 1, cancelled: 0, fillSumMs: 80 });
    expect(summary.totalMs).toBeGreaterThan(0);
    expect(entries[0].result.outputBytes).toEqual(text('filled with pca'));
    expect(entries[0].trial.xyz).toBeUndefined(); // samples are not kept
    expect(entries[0].trial.markers).toEqual(['A', 'B', 'C']);
  });

  it('uses no more lanes than files, and reads each file only when its turn comes', async () => {
    const { createClient, log } = fakeClients();
    const loaded = [];
    const entries = createEntries(
      ['a.trc', 'b.trc'].map((name) => ({
        name,
        load: async () => {
          loaded.push(name);
          return text(`data of ${name}`);
        },
      })),
    );
    const summary = await runBatch(entries, { createClient, workers: 7 });
    expect(summary.workers).toBe(2);
    expect(log.created).toBe(2);
    expect(loaded).toEqual(['a.trc', 'b.trc']);
    expect(entries.every((e) => e.status === 'done')).toBe(true);
  });

  it('reads every file as asked ("0, 0, 0 is a gap": the CLI\'s --zeros-missing)', async () => {
    const { createClient, log } = fakeClients();
    const entries = createEntries(
      ['a.trc', 'b.trc', 'c.trc'].map((name) => ({ name, bytes: text(`data of ${name}`) })),
    );
    await runBatch(entries, { createClient, workers: 2, read: { zerosMissing: true } });
    expect(log.opened.map((o) => o.read)).toEqual([0, 1, 2].map(() => ({ zerosMissing: true })));
    const plain = fakeClients();
    await runBatch(createEntries([{ name: 'd.trc', bytes: text('data of d') }]), { createClient: plain.createClient });
    expect(plain.log.opened[0].read).toEqual({});
  });

  it('skips entries refused beforehand and survives a worker that cannot start', async () => {
    const { createClient } = fakeClients();
    const entries = createEntries(inputs(3));
    entries[0].status = 'failed';
    entries[0].message = 'too large';
    let calls = 0;
    const summary = await runBatch(entries, {
      createClient: (lane) => {
        if (calls++ === 0) throw new Error('Worker is not defined');
        return createClient(lane);
      },
      workers: 1,
    });
    expect(entries.map(statusText)).toEqual([
      'failed: too large',
      'failed: could not start a worker: Worker is not defined',
      'done: 1 of 2 gaps filled',
    ]);
    expect(summary).toMatchObject({ done: 1, failed: 1 });
  });

  it('cancel: the running files and the queued ones end cancelled, every client disposed', async () => {
    const { createClient, log } = fakeClients({ delay: () => 20 });
    const entries = createEntries(inputs(6));
    const abort = new AbortController();
    const run = runBatch(entries, { createClient, workers: 2, signal: abort.signal });
    await new Promise((r) => setTimeout(r, 5));
    abort.abort();
    const summary = await run;
    expect(entries.map((e) => e.status)).toEqual(Array(6).fill('cancelled'));
    expect(summary).toMatchObject({ done: 0, failed: 0, cancelled: 6 });
    expect(log.created).toBe(2);
    expect(log.clients.every((c) => c.disposed)).toBe(true);
  });

  it('cancel while a file is still being read: the batch still ends', async () => {
    const { createClient } = fakeClients();
    let release;
    const entries = createEntries([
      { name: 'slow.trc', load: () => new Promise((resolve) => (release = () => resolve(text('slow data')))) },
      { name: 'next.trc', bytes: text('next data') },
    ]);
    const abort = new AbortController();
    const run = runBatch(entries, { createClient, workers: 1, signal: abort.signal });
    await new Promise((r) => setTimeout(r, 5));
    abort.abort();
    release();
    const summary = await run;
    expect(entries.map((e) => e.status)).toEqual(['cancelled', 'cancelled']);
    expect(summary.cancelled).toBe(2);
  }, 3000);
});

describe('training on other trials', () => {
  it('each fill gets the checked trials but itself as training, by their path and bytes', async () => {
    const { createClient, log } = fakeClients();
    const entries = createEntries([
      { name: 'a.trc', bytes: text('trial a') },
      { name: 'b.trc', path: 'sub/b.trc', load: async () => text('trial b') },
      { name: 'c.trc', bytes: text('trial c') },
    ]);
    const training = [entries[0], entries[1]];
    await runBatch(entries, { createClient, workers: 1, training });
    const named = log.contexts.map((c) => (c.training || []).map((t) => [t.name, new TextDecoder().decode(t.bytes)]));
    expect(named).toEqual([
      [['sub/b.trc', 'trial b']],
      [['a.trc', 'trial a']],
      [
        ['a.trc', 'trial a'],
        ['sub/b.trc', 'trial b'],
      ],
    ]);
    expect(entries.map((e) => e.status)).toEqual(['done', 'done', 'done']);
  });

  it('without training the context has none; requeue makes a finished batch fillable again', async () => {
    const { createClient, log } = fakeClients();
    const entries = createEntries(inputs(2, { bad: [1] }));
    entries.push(...createEntries([{ name: 'refused.trc' }]).map((e) => ({ ...e, index: 2, status: 'failed' })));
    await runBatch(entries, { createClient, workers: 1 });
    expect(log.contexts.every((c) => !('training' in c))).toBe(true);
    requeue(entries);
    // read files are queued again (the one that failed to open too); one refused before reading stays failed
    expect(entries.map((e) => e.status)).toEqual(['queued', 'queued', 'failed']);
    expect(entries[0].result).toBe(null);
  });

  it('a done row names the trials it was trained on', () => {
    const entry = {
      status: 'done',
      result: { report: { filledCount: 2, unfilledCount: 0, trainedOn: ['a.trc', 'b.trc'] } },
    };
    expect(statusText(entry)).toBe('done: 2 of 2 gaps filled · trained on a.trc, b.trc');
  });
});

describe('status text', () => {
  it('says queued, filling n/m, done and failed', () => {
    const [e] = createEntries([{ name: 'x.trc' }]);
    expect(statusText(e)).toBe('queued');
    Object.assign(e, { status: 'filling' });
    expect(statusText(e)).toBe('filling');
    Object.assign(e, { done: 3, total: 7 });
    expect(statusText(e)).toBe('filling 3/7');
    Object.assign(e, { status: 'done', result: { report: { filledCount: 4, unfilledCount: 0 } } });
    expect(statusText(e)).toBe('done: 4 of 4 gaps filled');
    Object.assign(e, { status: 'failed', message: 'empty file' });
    expect(statusText(e)).toBe('failed: empty file');
  });
});

async function finishedBatch() {
  const { createClient } = fakeClients();
  const entries = createEntries([
    { name: 'walk.trc', bytes: text('walk data') },
    { name: 'bad, "odd" name.trc', bytes: text('bad file') },
    { name: 'WALK.csv', path: 'sub/WALK.csv', bytes: text('second walk') },
  ]);
  await runBatch(entries, { createClient, workers: 2, options: { method: 'pca' } });
  return entries;
}

describe('summary.csv', () => {
  it("each file's fill is named by its path in the batch and its output by its name in the zip", async () => {
    const { createClient, log } = fakeClients();
    const entries = createEntries([
      { name: 'walk.trc', bytes: text('walk data') },
      { name: 'WALK.csv', path: 'sub/WALK.csv', bytes: text('second walk') },
    ]);
    await runBatch(entries, { createClient, workers: 1, options: { method: 'pca' } });
    expect(log.contexts).toEqual([
      { file: 'walk.trc', output: 'walk_filled.trc' },
      { file: 'sub/WALK.csv', output: 'WALK_2_filled.csv' },
    ]);
    expect(entries.map((e) => e.stem)).toEqual(['walk', 'WALK_2']);
  });

  it("one row per file: the fill's own line, or what the core needs for a file not filled", async () => {
    const entries = await finishedBatch();
    entries.push(...createEntries([{ name: 'later.trc' }]).map((e) => ({ ...e, index: 3, status: 'cancelled' })));
    expect(summaryRows(entries)).toEqual([
      { file: 'walk.trc', status: 'done', summaryLine: '"walk.trc",3,9,2,1,1,2,mm,done,"A 2-3",""\n' },
      { file: 'bad, "odd" name.trc', status: 'failed', error: 'line 1: not a marker file header' },
      { file: 'sub/WALK.csv', status: 'done', summaryLine: '"sub/WALK.csv",3,11,2,1,1,2,mm,done,"A 2-3",""\n' },
      { file: 'later.trc', status: 'cancelled', error: '' },
    ]);
    // the worker's summary request, with the core's own lines (the wasm module)
    const csv = summaryCsv(await moduleEngine(), summaryRows(entries));
    expect(csv).toBe(
      [
        'file,markers,frames,gaps,filled,not_filled,expected_error_mm,units,status,filled_ranges,error',
        '"walk.trc",3,9,2,1,1,2,mm,done,"A 2-3",""',
        '"bad, ""odd"" name.trc",,,,,,,,failed,"","line 1: not a marker file header"',
        '"sub/WALK.csv",3,11,2,1,1,2,mm,done,"A 2-3",""',
        '"later.trc",,,,,,,,cancelled,"",""',
        '',
      ].join('\n'),
    );
  });

  it("the batch table's expected error is the summary line's, in mm", () => {
    const line = '"a, b.trc",3,9,2,1,1,0.2712,m,done,"A 2-3",""\n';
    expect(summaryRecord(SUMMARY_HEADER, line)).toMatchObject({ file: 'a, b.trc', units: 'm', status: 'done' });
    expect(summaryExpectedMm(SUMMARY_HEADER, line)).toBe(0.2712);
    expect(summaryExpectedMm(SUMMARY_HEADER, '"x.trc",3,9,2,0,2,,mm,done,"",""\n')).toBe(null);
    expect(summaryExpectedMm('', line)).toBe(null);
    expect(csvCells('"a ""q""",,x')).toEqual(['a "q"', '', 'x']);
  });
});

describe('zip entry names', () => {
  it('keep the single-file names, and number later files whose stem is taken (any case)', () => {
    // (the stem is the single-file rule's, shared/names.js stemOf: a folder
    // in the name stays, as it does for a download)
    const names = ['Gait.c3d', 'Gait.trc', 'gait.csv', 'Gait_2.trc', 'a.b.trc', 'dir/x.trc', 'noext'];
    expect(uniqueStems(names)).toEqual(['Gait', 'Gait_2', 'gait_3', 'Gait_2_2', 'a.b', 'dir/x', 'noext']);
    for (const name of ['walk.trc', 'a.b.c3d', 'markers.csv', 'lab.v2/walk', '.trc', '']) {
      const [stem] = uniqueStems([name]);
      expect(filledName(name, 'csv', stem)).toBe(filledName(name, 'csv'));
      expect(reportName(name, stem)).toBe(reportName(name));
    }
    expect(filledName('Gait.trc', 'trc', 'Gait_2')).toBe('Gait_2_filled.trc');
    expect(reportName('Gait.trc', 'Gait_2')).toBe('Gait_2_filled_report.json');
  });
});

describe('zip', () => {
  it('holds summary.csv, each filled file byte for byte and its report; failed files have none', async () => {
    const entries = await finishedBatch();
    // a binary output (as a C3D is): every byte value, NULs included
    entries[2].result.outputBytes = Uint8Array.from({ length: 70000 }, (_, i) => (i * 7919) % 256);
    const csv = `${SUMMARY_HEADER}"walk.trc",3,9,2,1,1,2,mm,done,"A 2-3",""\n`;
    let pauses = 0;
    const zip = await zipFiles(batchFiles(entries, csv), {
      chunkSize: 4096,
      pause: async () => pauses++,
    });
    expect(pauses).toBeGreaterThan(17); // 70000 / 4096 chunks: the thread was let go between them
    const files = unzipSync(zip);
    expect(Object.keys(files)).toEqual([
      'summary.csv',
      'walk_filled.trc',
      'walk_filled_report.json',
      'WALK_2_filled.csv',
      'WALK_2_filled_report.json',
    ]);
    expect(strFromU8(files['summary.csv'])).toBe(csv);
    expect(strFromU8(files['walk_filled.trc'])).toBe('filled with pca');
    expect(Buffer.from(files['WALK_2_filled.csv']).equals(Buffer.from(entries[2].result.outputBytes))).toBe(true);
    // the core's report, as it wrote it (pretty-printed)
    const reportText = strFromU8(files['WALK_2_filled_report.json']);
    expect(reportText).toBe(JSON.stringify(JSON.parse(entries[2].result.reportJson), null, 2) + '\n');
    const report = JSON.parse(reportText);
    expect(report).toMatchObject({ file: 'sub/WALK.csv', output: 'WALK_2_filled.csv', filled: 1, not_filled: 1 });
    expect(report.gaps.map((g) => g.status)).toEqual(['filled', 'not filled: needs data on both sides']);
    expect(report.gaps[0]).toMatchObject({ first_frame: 2, last_frame: 3 });
  });

  it('an empty file is a valid entry', async () => {
    const files = unzipSync(await zipFiles([{ name: 'empty.csv', data: new Uint8Array(0) }]));
    expect(files['empty.csv'].length).toBe(0);
  });
});

describe('reading a file', () => {
  it('a large file is streamed into one buffer, byte for byte', async () => {
    const bytes = Uint8Array.from({ length: 3_000_000 }, (_, i) => (i * 31) % 251);
    const blob = new Blob([bytes.subarray(0, 1_000_000), bytes.subarray(1_000_000)]);
    const streamed = await readFileBytes(blob, { streamAbove: 1000 });
    expect(Buffer.from(streamed).equals(Buffer.from(bytes))).toBe(true);
    expect(Buffer.from(await readFileBytes(blob)).equals(Buffer.from(bytes))).toBe(true);
  });
});

describe('dropped folders', () => {
  // FileSystemEntry stand-ins; readEntries hands out 2 at a time, as the
  // real one does in batches.
  function dir(name, fullPath, children) {
    return {
      name,
      fullPath,
      isDirectory: true,
      isFile: false,
      createReader() {
        let i = 0;
        return { readEntries: (ok) => setTimeout(() => ok(children.slice(i, (i += 2)))) };
      },
    };
  }
  const file = (fullPath) => {
    const name = fullPath.split('/').pop();
    return { name, fullPath, isFile: true, isDirectory: false, file: (ok) => ok({ name, size: 1 }) };
  };

  it('walks every level, keeps marker files inside folders, sorts by path', async () => {
    const tree = dir('lab', '/lab', [
      file('/lab/b.trc'),
      file('/lab/notes.md'),
      file('/lab/.hidden.trc'),
      dir('day2', '/lab/day2', [file('/lab/day2/a.c3d'), file('/lab/day2/video.mp4'), file('/lab/day2/c.CSV')]),
      file('/lab/a.tsv'),
    ]);
    const got = await filesFromEntries([tree, file('/readme.pdf')], isMarkerFileName);
    expect(got.map((f) => f.path)).toEqual([
      'lab/a.tsv',
      'lab/b.trc',
      'lab/day2/a.c3d',
      'lab/day2/c.CSV',
      'readme.pdf',
    ]);
    expect(got[2].file.name).toBe('a.c3d');
  });

  it('marker file names', () => {
    expect(['x.trc', 'y.C3D', 'z.csv', 'w.tsv', 'v.txt'].every(isMarkerFileName)).toBe(true);
    expect(['x.mat', '.x.trc', 'x.trc.bak', 'README'].some(isMarkerFileName)).toBe(false);
  });
});

describe('decimateColumns (display only)', () => {
  // A seeded generator so a failure reproduces.
  function rng(seed) {
    let s = seed >>> 0;
    return () => (s = (s * 1664525 + 1013904223) >>> 0) / 2 ** 32;
  }

  function series(n, seed) {
    const r = rng(seed);
    const t = Array.from({ length: n }, (_, i) => i / 100);
    const cols = [];
    for (let j = 0; j < 4; j++) {
      let v = 0;
      cols.push(
        Array.from({ length: n }, () => {
          v += r() - 0.5;
          return v;
        }),
      );
    }
    // gaps: one-frame, short and long runs, at the ends too; column 1 holds NaN
    for (const [j, a, b] of [
      [0, 0, 4],
      [0, 500, 500],
      [0, 1203, 1207],
      [0, 3000, 5200],
      [1, 777, 780],
      [2, 9990, 9999],
      [3, 4000, 4000],
    ]) {
      for (let f = a; f <= b; f++) cols[j][f] = j === 1 ? NaN : null;
    }
    return [t, ...cols];
  }

  const isGap = (v) => v == null || Number.isNaN(v);

  it('keeps each bucket’s min and max, every gap and its exact edges, and nothing else', () => {
    const n = 10000;
    const data = series(n, 42);
    const buckets = 300;
    const width = Math.ceil(n / buckets);
    const { data: out, index } = decimateColumns(data, buckets);
    expect(out[0].length).toBeLessThan(n / 10);
    expect(out[0]).toEqual(index.map((f) => data[0][f]));
    for (let i = 1; i < index.length; i++) expect(index[i]).toBeGreaterThan(index[i - 1]);
    for (let j = 1; j < data.length; j++) {
      const src = data[j];
      const dst = out[j];
      // a gap in the output exactly where the source has one
      index.forEach((f, i) => expect(dst[i] === null).toBe(isGap(src[f])));
      // every gap edge of the source is a pair of adjacent output points
      for (let f = 1; f < n; f++) {
        if (isGap(src[f]) === isGap(src[f - 1])) continue;
        const i = index.indexOf(f);
        expect(i).toBeGreaterThan(0);
        expect(index[i - 1]).toBe(f - 1);
      }
      // per bucket, the same min and max as the source
      for (let b = 0; b * width < n; b++) {
        const lo = b * width;
        const hi = Math.min(n, lo + width);
        const srcValues = src.slice(lo, hi).filter((v) => !isGap(v));
        const dstValues = dst.filter((v, i) => index[i] >= lo && index[i] < hi && v !== null);
        if (!srcValues.length) {
          expect(dstValues).toEqual([]);
          continue;
        }
        expect(Math.min(...dstValues)).toBe(Math.min(...srcValues));
        expect(Math.max(...dstValues)).toBe(Math.max(...srcValues));
        for (const v of dstValues) expect(srcValues).toContain(v);
      }
    }
  });

  it('typed columns (NaN where missing) thin to the same points as arrays with null', () => {
    const m = 2;
    const n = 30000;
    const original = new Float64Array(m * n * 3).map((_, i) => Math.cos(i / 977) * 100);
    const filled = original.slice();
    for (let f = 7000; f < 7400; f++) original.fill(NaN, (f * m + 1) * 3, (f * m + 2) * 3);
    for (let f = 100; f < 103; f++)
      (filled.fill(NaN, (f * m + 1) * 3, (f * m + 2) * 3), original.fill(NaN, (f * m + 1) * 3, (f * m + 2) * 3));
    const t = timeAxis(n, 100);
    const plain = markerSeries(original, filled, m, n, 1, t).data;
    const typed = markerSeries(original, filled, m, n, 1, t, { typed: true }).data;
    expect(typed[1]).toBeInstanceOf(Float64Array);
    expect(Number.isNaN(typed[1][7100])).toBe(true);
    expect(decimateColumns(typed, 700)).toEqual(decimateColumns(plain, 700));
    // not thinned: still plain arrays with null, as uPlot needs
    const short = decimateColumns(typed, 20000).data;
    expect(Array.isArray(short[1])).toBe(true);
    expect(short).toEqual(plain);
  });

  it('gives a short series back untouched', () => {
    const data = series(500, 1);
    const got = decimateColumns(data, 300);
    expect(got.data).toBe(data);
    expect(got.index).toBe(null);
  });

  it('on a marker’s real series: the filled run stays joined to the measured line', () => {
    // 1 marker x 6000 frames, frames 2000..2099 missing and filled
    const m = 1;
    const n = 6000;
    const original = new Float64Array(n * 3).map((_, i) => Math.sin(i / 300));
    const filled = original.slice();
    for (let f = 2000; f < 2100; f++) original.fill(NaN, f * 3, f * 3 + 3);
    const { data } = markerSeries(original, filled, m, n, 0, timeAxis(n, 100));
    const { data: out, index } = decimateColumns(data, 200);
    // the filled series' first and last points are the measured neighbours
    const filledAt = index.filter((f, i) => out[2][i] !== null);
    expect(filledAt[0]).toBe(1999);
    expect(filledAt[filledAt.length - 1]).toBe(2100);
    expect(out[1][index.indexOf(1999)]).toBe(data[1][1999]);
    expect(out[1][index.indexOf(2000)]).toBe(null);
    expect(out[1][index.indexOf(2100)]).toBe(data[1][2100]);
  });
});
