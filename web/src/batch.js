// Many files at once: a queue worked off by a pool of workers (one
// GaplessClient each, so one wasm instance each), the per-file status text,
// the zip's entry names, summary.csv, and the zip itself. No DOM here: the
// page's batch panel (batch-panel.js) draws what this computes, and Vitest
// drives it with fake clients.
import { Zip, ZipDeflate } from 'fflate';
import { buildReport, gapRows } from './io.js';

const defaultNow = () => (globalThis.performance ? performance.now() : Date.now());

// navigator.hardwareConcurrency − 1 (the page's own thread keeps a core), at
// least 1.
export function poolSize(hardwareConcurrency) {
  const n = Math.floor(Number(hardwareConcurrency) || 0);
  return Math.max(1, n - 1);
}

// What a folder's files are kept as: marker-data extensions only, no hidden
// files (a dropped folder often holds videos, .mat files, notes...).
export function isMarkerFileName(name) {
  const base = String(name || '')
    .split(/[\\/]/)
    .pop();
  return !base.startsWith('.') && /\.(trc|csv|tsv|c3d|txt)$/i.test(base);
}

// One entry per input file. `input`: {name, path?, bytes?, load?} where
// load() resolves to the bytes (read when the file's turn comes).
export function createEntries(inputs) {
  return inputs.map((input, index) => ({
    index,
    name: input.name,
    path: input.path || input.name,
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
      const { filledCount, unfilledCount } = entry.result.report;
      return `done: ${filledCount} of ${filledCount + unfilledCount} gaps filled`;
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
// createClient(lane) -> {open(name, bytes), fill(options, onProgress),
// dispose()} (a GaplessClient). A client whose file failed is disposed and
// the next file gets a fresh one, so a worker left broken by one file cannot
// fail the rest. onUpdate(entry) after every change. Resolves to
// {totalMs, fillSumMs, wallSumMs, workers, done, failed, cancelled}.
export async function runBatch(
  entries,
  { createClient, workers = 1, options = {}, onUpdate = () => {}, now = defaultNow, signal } = {},
) {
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
      const opened = await client.open(entry.name, entry.bytes);
      entry.openMs = now() - start;
      entry.trial = slimTrial(opened.trial);
      onUpdate(entry);
      const filled = await client.fill(options, ({ done, total }) => {
        entry.done = done;
        entry.total = total;
        onUpdate(entry);
      });
      entry.result = {
        report: filled.report,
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

const stemOf = (name) =>
  String(name || 'trial')
    .split(/[\\/]/)
    .pop()
    .replace(/\.[^.]*$/, '') || 'trial';

// One stem per input for its zip entries (`<stem>_filled.<ext>`,
// `<stem>_filled_report.json`): the file name without its extension, with
// _2, _3, ... for later files whose stem is already taken. Compared without
// case, since the zip may be unpacked on a case-insensitive file system.
// Gait.c3d and Gait.trc would otherwise write the same report name.
export function uniqueStems(names) {
  const taken = new Set();
  return names.map((name) => {
    const stem = stemOf(name);
    let candidate = stem;
    for (let k = 2; taken.has(candidate.toLowerCase()); k++) candidate = `${stem}_${k}`;
    taken.add(candidate.toLowerCase());
    return candidate;
  });
}

// As io.js's filledName/reportName, from a stem.
export const filledEntryName = (stem, extension) => `${stem}_filled.${extension}`;
export const reportEntryName = (stem) => `${stem}_filled_report.json`;

export const SUMMARY_COLUMNS = [
  'file',
  'markers',
  'frames',
  'gaps',
  'filled',
  'not_filled',
  'expected_error_mean',
  'status',
];

function csvField(value) {
  const s = value == null ? '' : String(value);
  return /[",\r\n]|^\s|\s$/.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
}

// Mean over the gaps of the self-validated error of the method that filled
// each (file units); null when no gap has one.
export function expectedErrorMean(entry) {
  if (!entry.result || !entry.trial) return null;
  const errors = gapRows(entry.trial, entry.result.report)
    .map((r) => r.expectedError)
    .filter((x) => x != null && Number.isFinite(x));
  return errors.length ? errors.reduce((a, b) => a + b, 0) / errors.length : null;
}

// One row per entry, in input order; the status column is the table's text.
export function summaryRows(entries) {
  return entries.map((e) => {
    const t = e.trial;
    const r = e.result?.report;
    const err = expectedErrorMean(e);
    return {
      file: e.path,
      markers: t ? t.markers.length : '',
      frames: t ? t.numFrames : '',
      gaps: t ? t.gaps.length : '',
      filled: r ? r.filledCount : '',
      not_filled: r ? r.unfilledCount : '',
      expected_error_mean: err == null ? '' : Number(err.toPrecision(6)),
      status: statusText(e),
    };
  });
}

export function summaryCsv(entries) {
  const lines = [SUMMARY_COLUMNS.join(',')];
  for (const row of summaryRows(entries)) lines.push(SUMMARY_COLUMNS.map((c) => csvField(row[c])).join(','));
  return lines.join('\n') + '\n';
}

// The zip's files: summary.csv, then per filled input its output (the bytes
// the core wrote: a C3D stays binary) and its JSON report.
export function batchFiles(entries, options) {
  const stems = uniqueStems(entries.map((e) => e.name));
  const files = [{ name: 'summary.csv', data: new TextEncoder().encode(summaryCsv(entries)) }];
  entries.forEach((e, i) => {
    if (e.status !== 'done') return;
    const output = filledEntryName(stems[i], e.result.extension);
    const report = buildReport({
      fileName: e.path,
      outputName: output,
      trial: e.trial,
      result: e.result,
      options,
      fillMs: e.result.fillMs,
    });
    files.push({ name: output, data: e.result.outputBytes });
    files.push({ name: reportEntryName(stems[i]), data: new TextEncoder().encode(JSON.stringify(report, null, 2)) });
  });
  return files;
}

const nextTask = () => new Promise((resolve) => setTimeout(resolve, 0));

// A zip of [{name, data: Uint8Array}], deflated in chunks with a pause
// between them so the page's thread is never held for long (fflate's async
// zip would start workers from blob: URLs, which the page's CSP refuses).
export async function zipFiles(files, { level = 6, chunkSize = 1 << 18, pause = nextTask } = {}) {
  const parts = [];
  let failure = null;
  let finished = false;
  const zip = new Zip((err, chunk, final) => {
    if (err) failure = err;
    else parts.push(chunk);
    if (final) finished = true;
  });
  for (const { name, data } of files) {
    const entry = new ZipDeflate(name, { level });
    zip.add(entry);
    if (!data.length) entry.push(new Uint8Array(0), true);
    for (let i = 0; i < data.length; i += chunkSize) {
      entry.push(data.subarray(i, i + chunkSize), i + chunkSize >= data.length);
      if (failure) throw failure;
      await pause();
    }
  }
  zip.end();
  if (failure) throw failure;
  if (!finished) throw new Error('the zip did not finish');
  const out = new Uint8Array(parts.reduce((n, p) => n + p.length, 0));
  let offset = 0;
  for (const p of parts) {
    out.set(p, offset);
    offset += p.length;
  }
  return out;
}
