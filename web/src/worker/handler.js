// The worker's side of the protocol (shared/protocol.js): requests in,
// replies out, through one wasm engine. No DOM and no Worker global here, so
// Vitest drives it with a fake engine.
import { buildSkeleton } from '../shared/skeleton.js';
import { chooseUpAxis } from '../shared/geometry.js';
import { OUT_OF_MEMORY } from '../shared/protocol.js';
import { readOf } from '../shared/options.js';

// A wasm trap or an Emscripten abort leaves the module's state undefined; after
// running out of memory the wasm memory (which never shrinks) stays at its
// peak. Either way only a fresh worker is safe.
export function isFatalError(err) {
  const message = err && err.message ? String(err.message) : String(err);
  const trap = typeof WebAssembly !== 'undefined' && err instanceof WebAssembly.RuntimeError;
  return trap || /^Aborted\(/.test(message) || OUT_OF_MEMORY.test(message);
}

// What a fill and a review reply carry of the engine's result: the trial's
// samples, the report (for the page's views), the core's JSON report and
// summary.csv line (what is downloaded), the file's bytes.
function resultFields(result, engine) {
  return {
    xyz: result.xyz,
    report: result.report,
    reportJson: result.reportJson,
    summaryLine: result.summaryLine,
    summaryHeader: engine.summaryHeader ? engine.summaryHeader() : '',
    outputBytes: result.output,
    extension: result.extension,
  };
}

// The result's arrays, transferred rather than copied: the samples, the
// file, and per gap the fill auto held back and every candidate's fill.
function transferOf(result) {
  const buffers = new Set([result.xyz.buffer, result.output.buffer]);
  for (const g of result.report?.gaps || []) {
    if (g.held) buffers.add(g.held.buffer);
    for (const a of g.alternatives || []) if (a.xyz) buffers.add(a.xyz.buffer);
  }
  return [...buffers];
}

// summary.csv of a batch: the core's header, then per row the fill's own
// line (summaryLine) or, for a file that was not filled, the core's line for
// {file, status, error}.
export function summaryCsv(engine, rows) {
  const lines = rows.map((row) => {
    const line = typeof row.summaryLine === 'string' && row.summaryLine ? row.summaryLine : null;
    const text =
      line ??
      engine.summaryLine({
        file: String(row.file ?? ''),
        status: String(row.status ?? ''),
        error: String(row.error ?? ''),
      });
    return text.endsWith('\n') ? text : `${text}\n`;
  });
  return engine.summaryHeader() + lines.join('');
}

const now = () => (globalThis.performance ? performance.now() : Date.now());

// Worker side. `loadEngine()` resolves to an engine (engine.js). `post(msg,
// transfer)` sends a reply. The opened file stays parsed in the worker (a
// handle into wasm) so a fill needs neither a second upload nor a re-parse.
export function createHandler(loadEngine) {
  let enginePromise = null;
  let current = null; // {name, handle}
  const engine = () => (enginePromise ||= Promise.resolve().then(loadEngine));

  // The report's names: the page's, else the open file's.
  const contextFor = (context) => {
    const c = context || {};
    return {
      file: typeof c.file === 'string' ? c.file : current.name || '',
      output: typeof c.output === 'string' ? c.output : '',
      alternatives: c.alternatives === true,
      ...(Array.isArray(c.training) ? { training: c.training } : {}),
      // training trials are read as the open file was (the CLI's one
      // --zeros-missing for every file it reads)
      read: current.read,
    };
  };

  return async function handle(msg, post) {
    const { id, type } = msg || {};
    try {
      if (type === 'init') {
        const e = await engine();
        post({ id, type: 'ready', version: e.version(), defaults: e.defaults ? e.defaults() : {} });
      } else if (type === 'open') {
        const e = await engine();
        const bytes = msg.bytes instanceof Uint8Array ? msg.bytes : new Uint8Array(msg.bytes);
        // A new file replaces the open one, even when it fails to parse.
        if (current) e.close(current.handle);
        current = null;
        const read = readOf(msg.read);
        const trial = e.open(bytes, read);
        current = { name: msg.name, handle: trial.handle, read };
        const m = trial.markers.length;
        const n = trial.numFrames;
        const skeleton = buildSkeleton(trial.markers, trial.xyz, n);
        const upAxis = chooseUpAxis(trial.xyz, m, n);
        post({ id, type: 'opened', trial, skeleton, upAxis }, [
          trial.xyz.buffer,
          trial.frameNumbers.buffer,
          trial.times.buffer,
        ]);
      } else if (type === 'fill') {
        const e = await engine();
        if (!current) throw new Error('no file is open');
        const t0 = now();
        const result = e.fillOpened(
          current.handle,
          msg.options || {},
          (done, total, marker) => post({ id, type: 'progress', done, total, marker }),
          contextFor(msg.context),
        );
        const fillMs = now() - t0;
        post({ id, type: 'filled', ...resultFields(result, e), fillMs, timings: result.timings }, transferOf(result));
      } else if (type === 'review') {
        const e = await engine();
        if (!current) throw new Error('no file is open');
        const result = e.review(current.handle, msg.decisions || [], contextFor(msg.context));
        post({ id, type: 'reviewed', ...resultFields(result, e) }, transferOf(result));
      } else if (type === 'summary') {
        const e = await engine();
        post({ id, type: 'summarized', csv: summaryCsv(e, msg.rows || []) });
      } else {
        throw new Error(`unknown request type "${type}"`);
      }
    } catch (err) {
      const message = err && err.message ? err.message : String(err);
      post(isFatalError(err) ? { id, type: 'error', message, fatal: true } : { id, type: 'error', message });
    }
  };
}
