// The worker protocol: typed requests from the page, typed replies from the
// worker. The worker's side (createHandler) is a plain function so Vitest can
// drive it without a Worker; the page's side (GaplessClient) owns the worker
// and implements Cancel as terminate + respawn.
//
// Requests  {id, type: 'init'}
//           {id, type: 'open', name, bytes: Uint8Array}
//           {id, type: 'fill', options}
// Replies   {id, type: 'ready', version}
//           {id, type: 'opened', trial, skeleton, upAxis}
//           {id, type: 'progress', done, total, marker}
//           {id, type: 'filled', xyz, report, outputBytes, extension, fillMs, timings}
//           {id, type: 'error', message}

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
        post({ id, type: 'ready', version: e.version() });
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
      post({ id, type: 'error', message: err && err.message ? err.message : String(err) });
    }
  };
}

// Page side. `createWorker()` returns a Worker (or anything with
// postMessage/terminate/onmessage/onerror).
export class GaplessClient {
  constructor(createWorker) {
    this.createWorker = createWorker;
    this.nextId = 1;
    this.pending = new Map();
    this.spawn();
  }

  spawn() {
    const worker = this.createWorker();
    this.worker = worker;
    worker.onmessage = (e) => this.onReply(e.data);
    worker.onerror = (e) => {
      if (e && e.preventDefault) e.preventDefault();
      this.failAll(new Error(`worker failed: ${(e && e.message) || 'could not start the worker'}`));
    };
    this.ready = this.request('init');
    // Keep an unhandled rejection from surfacing when nobody awaits `ready`.
    this.ready.catch(() => {});
  }

  request(type, payload = {}, { transfer = [], onProgress } = {}) {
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
    if (msg.type === 'error') entry.reject(new Error(msg.message));
    else entry.resolve(msg);
  }

  failAll(error) {
    const entries = [...this.pending.values()];
    this.pending.clear();
    for (const entry of entries) entry.reject(error);
  }

  // The bytes are copied (not transferred): the page keeps them so a
  // respawned worker can be given the file again.
  open(name, bytes) {
    return this.request('open', { name, bytes: bytes.slice() });
  }

  fill(options, onProgress) {
    return this.request('fill', { options }, { onProgress });
  }

  // Stops whatever runs (terminate) and starts a fresh worker; pending
  // requests reject with CancelledError.
  cancel() {
    this.worker.terminate();
    this.failAll(new CancelledError());
    this.spawn();
  }

  dispose() {
    this.worker.terminate();
    this.failAll(new CancelledError());
  }
}
