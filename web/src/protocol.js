// The worker protocol: typed requests from the page, typed replies from the
// worker. The worker's side (createHandler) is a plain function so Vitest can
// drive it without a Worker; the page's side (GaplessClient) owns the worker
// and implements Cancel as terminate + respawn.
//
// Requests  {id, type: 'init'}
//           {id, type: 'open', name, bytes: Uint8Array}
//           {id, type: 'fill', options}
// Replies   {id, type: 'ready', version, defaults}
//           {id, type: 'opened', trial, skeleton, upAxis}
//           {id, type: 'progress', done, total, marker}
//           {id, type: 'filled', xyz, report, outputBytes, extension, fillMs, timings}
//           {id, type: 'error', message, fatal?}
//
// `fatal` marks an error after which the worker's engine cannot be trusted
// (a wasm trap, an Emscripten abort, running out of memory): the client then
// replaces the worker, as it does when the worker dies (onerror).

import { buildSkeleton } from './skeleton.js';
import { chooseUpAxis } from './geometry.js';

export const REQUEST_TYPES = ['init', 'open', 'fill'];
export const REPLY_TYPES = ['ready', 'opened', 'progress', 'filled', 'error'];

export class CancelledError extends Error {
  constructor() {
    super('cancelled');
    this.name = 'CancelledError';
  }
}

// The worker stopped or its engine broke: pending requests reject with this,
// and a fresh worker is already starting. `outOfMemory` says why when it was
// the engine's memory.
export class EngineStoppedError extends Error {
  constructor(message, { outOfMemory = false } = {}) {
    super(message);
    this.name = 'EngineStoppedError';
    this.outOfMemory = outOfMemory;
  }
}

const OUT_OF_MEMORY = /\bout of memory\b|\bOOM\b|Array buffer allocation failed/i;

// A wasm trap or an Emscripten abort leaves the module's state undefined; after
// running out of memory the wasm memory (which never shrinks) stays at its
// peak. Either way only a fresh worker is safe.
export function isFatalError(err) {
  const message = err && err.message ? String(err.message) : String(err);
  const trap = typeof WebAssembly !== 'undefined' && err instanceof WebAssembly.RuntimeError;
  return trap || /^Aborted\(/.test(message) || OUT_OF_MEMORY.test(message);
}

const now = () => (globalThis.performance ? performance.now() : Date.now());

// Worker side. `loadEngine()` resolves to an engine (engine.js). `post(msg,
// transfer)` sends a reply. The opened file stays parsed in the worker (a
// handle into wasm) so a fill needs neither a second upload nor a re-parse.
export function createHandler(loadEngine) {
  let enginePromise = null;
  let current = null; // {name, bytes}
  const engine = () => (enginePromise ||= Promise.resolve().then(loadEngine));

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
        const trial = e.open(bytes);
        current = { name: msg.name, handle: trial.handle };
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
        const result = e.fillOpened(current.handle, msg.options || {}, (done, total, marker) =>
          post({ id, type: 'progress', done, total, marker }),
        );
        const fillMs = now() - t0;
        const outputBytes = result.output;
        post(
          {
            id,
            type: 'filled',
            xyz: result.xyz,
            report: result.report,
            outputBytes,
            extension: result.extension,
            fillMs,
            timings: result.timings,
          },
          [result.xyz.buffer, outputBytes.buffer],
        );
      } else {
        throw new Error(`unknown request type "${type}"`);
      }
    } catch (err) {
      const message = err && err.message ? err.message : String(err);
      post(isFatalError(err) ? { id, type: 'error', message, fatal: true } : { id, type: 'error', message });
    }
  };
}

// Page side. `createWorker()` returns a Worker (or anything with
// postMessage/terminate/onmessage/onerror). `onStopped(error)` is called when
// a worker that had started dies or its engine breaks (EngineStoppedError);
// by then a fresh worker is starting and pending requests have rejected.
export class GaplessClient {
  constructor(createWorker, { onStopped } = {}) {
    this.createWorker = createWorker;
    this.onStopped = onStopped || (() => {});
    this.nextId = 1;
    this.pending = new Map();
    this.restarts = 0;
    this.spawn();
  }

  spawn() {
    const worker = this.createWorker();
    this.worker = worker;
    this.started = false;
    // Events from a worker already replaced (terminated) are ignored.
    worker.onmessage = (e) => {
      if (worker === this.worker) this.onReply(e.data);
    };
    worker.onerror = (e) => {
      if (e && e.preventDefault) e.preventDefault();
      if (worker !== this.worker) return;
      const reason = (e && e.message) || (this.started ? 'the worker failed' : 'could not start the worker');
      if (this.started) this.restart(new EngineStoppedError(reason));
      // A worker that never started would fail again: no respawn loop.
      else this.failAll(new Error(`worker failed: ${reason}`));
    };
    worker.onmessageerror = () => {
      if (worker === this.worker) this.restart(new EngineStoppedError('a reply from the worker could not be read'));
    };
    this.ready = this.request('init').then((reply) => {
      if (worker === this.worker) this.started = true;
      return reply;
    });
    // Keep an unhandled rejection from surfacing when nobody awaits `ready`.
    this.ready.catch(() => {});
  }

  request(type, payload = {}, { transfer = [], onProgress } = {}) {
    // A disposed client's worker would never answer.
    if (this.disposed) return Promise.reject(new CancelledError());
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, onProgress });
      this.worker.postMessage({ id, type, ...payload }, transfer);
    });
  }

  onReply(msg) {
    const entry = msg && this.pending.get(msg.id);
    if (!entry) return;
    if (msg.type === 'progress') {
      entry.onProgress?.(msg);
      return;
    }
    this.pending.delete(msg.id);
    if (msg.type === 'error' && msg.fatal) {
      const error = new EngineStoppedError(msg.message, { outOfMemory: OUT_OF_MEMORY.test(msg.message) });
      entry.reject(error);
      this.restart(error);
    } else if (msg.type === 'error') entry.reject(new Error(msg.message));
    else entry.resolve(msg);
  }

  failAll(error) {
    const entries = [...this.pending.values()];
    this.pending.clear();
    for (const entry of entries) entry.reject(error);
  }

  // The worker died or its engine broke: replace it, reject what was
  // pending with `error`, tell the page.
  restart(error) {
    this.restarts++;
    this.worker.terminate();
    this.failAll(error);
    this.spawn();
    this.onStopped(error);
  }

  // The page keeps its bytes (a respawned worker can be given the file
  // again): the worker gets a copy, transferred, not cloned. A large file is
  // copied a slice per task, so a 170 MB trial does not hold the page's
  // thread for seconds; requests made meanwhile wait for it, in order.
  open(name, bytes) {
    if (bytes.length <= COPY_SLICE) {
      return this.afterCopy(() => {
        const copy = bytes.slice();
        return this.request('open', { name, bytes: copy }, { transfer: [copy.buffer] });
      });
    }
    const copying = copyInSlices(bytes);
    const sent = this.afterCopy(() => copying).then((copy) => {
      if (this.copying === guard) this.copying = null;
      if (this.disposed) throw new CancelledError();
      return this.request('open', { name, bytes: copy }, { transfer: [copy.buffer] });
    });
    const guard = sent.catch(() => {});
    this.copying = guard;
    return sent;
  }

  fill(options, onProgress) {
    return this.afterCopy(() => this.request('fill', { options }, { onProgress }));
  }

  afterCopy(send) {
    return this.copying ? this.copying.then(send) : send();
  }

  // Stops whatever runs (terminate) and starts a fresh worker; pending
  // requests reject with CancelledError.
  cancel() {
    this.worker.terminate();
    this.failAll(new CancelledError());
    this.spawn();
  }

  dispose() {
    this.disposed = true;
    this.worker.terminate();
    this.failAll(new CancelledError());
  }
}

const COPY_SLICE = 2 * 1024 * 1024;

async function copyInSlices(bytes) {
  const copy = new Uint8Array(bytes.length);
  for (let i = 0; i < bytes.length; i += COPY_SLICE) {
    copy.set(bytes.subarray(i, i + COPY_SLICE), i);
    await new Promise((resolve) => setTimeout(resolve, 0));
  }
  return copy;
}
