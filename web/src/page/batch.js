// Many files at once: a queue worked off by a pool of workers (one
// GaplessClient each, so one wasm instance each) and the per-file status
// text. No DOM here: the page's batch panel (batch-panel.js) draws what this
// computes, downloads.js writes its zip, and Vitest drives it with fake
// clients.

import { filledName, uniqueStems } from '../shared/names.js';

const defaultNow = () => (globalThis.performance ? performance.now() : Date.now());

// navigator.hardwareConcurrency − 1 (the page's own thread keeps a core), at
// least 1.
export function poolSize(hardwareConcurrency) {
  const n = Math.floor(Number(hardwareConcurrency) || 0);
  return Math.max(1, n - 1);
}

// One entry per input file. `input`: {name, path?, bytes?, load?} where
// load() resolves to the bytes (read when the file's turn comes).
// Each entry's stem names its outputs (shared/names.js uniqueStems: a
// later file whose stem is taken gets _2, _3, ...).
export function createEntries(inputs) {
  const stems = uniqueStems(inputs.map((input) => input.name));
  return inputs.map((input, index) => ({
    index,
    name: input.name,
    path: input.path || input.name,
    stem: stems[index],
    bytes: input.bytes || null,
    load: input.load || null,
    status: 'queued',
    done: 0,
    total: 0,
    message: '',
    trial: null,
    result: null,
    openMs: null,
    fillMs: null,
    wallMs: null,
    worker: -1,
    train: false, // the user marked it as a training trial for the others
  }));
}

// "queued" / "filling" / "filling n/m" / "done: X of Y gaps filled" /
// "failed: <message>" / "cancelled". m counts the markers being filled.
export function statusText(entry) {
  switch (entry.status) {
    case 'queued':
      return 'queued';
    case 'filling':
      return entry.total > 0 ? `filling ${entry.done}/${entry.total}` : 'filling';
    case 'done': {
      const { filledCount, unfilledCount, trainedOn } = entry.result.report;
      const trained = trainedOn && trainedOn.length ? ` · trained on ${trainedOn.join(', ')}` : '';
      return `done: ${filledCount} of ${filledCount + unfilledCount} gaps filled${trained}`;
    }
    case 'failed':
      return `failed: ${entry.message || 'unknown error'}`;
    default:
      return entry.status;
  }
}

// What the report and summary need of a trial; the samples (xyz, times) are
// dropped so a long batch does not hold every trial in memory.
function slimTrial(t) {
  return {
    markers: t.markers,
    numFrames: t.numFrames,
    rate: t.rate,
    units: t.units,
    format: t.format,
    frameNumbers: t.frameNumbers,
    gaps: t.gaps,
  };
}

const isCancel = (e) => e && e.name === 'CancelledError';

// Works off the queued entries with at most `workers` clients at once.
// createClient(lane) -> {open(name, bytes, read), fill(options, onProgress,
// context), dispose()} (a GaplessClient). A client whose file failed is disposed and
// the next file gets a fresh one, so a worker left broken by one file cannot
// fail the rest. onUpdate(entry) after every change. `training`: entries
// whose frames train every other entry's fill (core fill_trained; never an
// entry's own). `read`: how every file is read ({zerosMissing}). Resolves to
// {totalMs, fillSumMs, wallSumMs, workers, done, failed, cancelled}.
export async function runBatch(
  entries,
  {
    createClient,
    workers = 1,
    options = {},
    read = {},
    onUpdate = () => {},
    now = defaultNow,
    signal,
    training = [],
  } = {},
) {
  for (const t of training) if (!t.bytes && t.load) t.bytes = await t.load();
  const queue = entries.filter((e) => e.status === 'queued');
  const lanes = Math.max(1, Math.min(Math.floor(workers) || 1, queue.length));
  const live = new Set();
  let cancelled = !!signal?.aborted;
  const abort = () => {
    cancelled = true;
    for (const c of live) c.dispose();
    live.clear();
  };
  signal?.addEventListener('abort', abort, { once: true });
  const t0 = now();
  let next = 0;

  async function processOne(client, entry, lane) {
    entry.status = 'filling';
    entry.worker = lane;
    entry.done = entry.total = 0;
    onUpdate(entry);
    const start = now();
    try {
      if (!entry.bytes && entry.load) entry.bytes = await entry.load();
      if (cancelled) throw Object.assign(new Error('cancelled'), { name: 'CancelledError' });
      const opened = await client.open(entry.name, entry.bytes, read);
      entry.openMs = now() - start;
      entry.trial = slimTrial(opened.trial);
      onUpdate(entry);
      // the core's report and summary line name the file by its path in
      // the batch, and its output by its name in the zip
      const context = { file: entry.path, output: filledName(entry.name, opened.trial.extension, entry.stem) };
      const trainOn = training.filter((t) => t !== entry && t.bytes);
      if (trainOn.length) context.training = trainOn.map((t) => ({ name: t.path, bytes: t.bytes }));
      const filled = await client.fill(
        options,
        ({ done, total }) => {
          entry.done = done;
          entry.total = total;
          onUpdate(entry);
        },
        context,
      );
      entry.result = {
        report: filled.report,
        reportJson: filled.reportJson,
        summaryLine: filled.summaryLine,
        summaryHeader: filled.summaryHeader,
        outputBytes: filled.outputBytes,
        extension: filled.extension,
        fillMs: filled.fillMs,
      };
      entry.fillMs = filled.fillMs;
      entry.wallMs = now() - start;
      entry.status = 'done';
      return true;
    } catch (e) {
      entry.wallMs = now() - start;
      if (cancelled || isCancel(e)) entry.status = 'cancelled';
      else {
        entry.status = 'failed';
        entry.message = (e && e.message) || String(e);
      }
      return false;
    } finally {
      onUpdate(entry);
    }
  }

  async function lane(index) {
    let client = null;
    const drop = () => {
      if (!client) return;
      if (live.delete(client)) client.dispose();
      client = null;
    };
    try {
      while (!cancelled && next < queue.length) {
        const entry = queue[next++];
        if (!client) {
          try {
            client = createClient(index);
          } catch (e) {
            entry.status = 'failed';
            entry.message = `could not start a worker: ${(e && e.message) || e}`;
            onUpdate(entry);
            continue;
          }
          live.add(client);
        }
        if (!(await processOne(client, entry, index))) drop();
      }
    } finally {
      drop();
    }
  }

  try {
    await Promise.all(Array.from({ length: lanes }, (_, i) => lane(i)));
  } finally {
    signal?.removeEventListener('abort', abort);
  }
  for (const e of queue) {
    if (e.status === 'queued') {
      e.status = 'cancelled';
      onUpdate(e);
    }
  }
  const count = (s) => queue.filter((e) => e.status === s).length;
  const sum = (key) => queue.reduce((s, e) => s + (e.status === 'done' ? e[key] : 0), 0);
  return {
    totalMs: now() - t0,
    fillSumMs: sum('fillMs'),
    wallSumMs: sum('wallMs'),
    workers: lanes,
    done: count('done'),
    failed: count('failed'),
    cancelled: count('cancelled'),
  };
}

// The entries again as they were before their fill, for another run (with
// other training trials): every one that was read is queued again.
export function requeue(entries) {
  for (const e of entries) {
    if (e.status === 'failed' && !e.bytes) continue; // refused or unreadable: stays failed
    Object.assign(e, { status: 'queued', done: 0, total: 0, message: '', result: null, fillMs: null, wallMs: null });
  }
  return entries;
}
