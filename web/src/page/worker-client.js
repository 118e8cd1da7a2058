// The page's side of the protocol (shared/protocol.js): owns the worker,
// numbers the requests, routes progress, and replaces the worker when it is
// cancelled, dies or its engine breaks.
import { CancelledError, EngineStoppedError, OUT_OF_MEMORY } from '../shared/protocol.js';

// `createWorker()` returns a Worker (or anything with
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
  // `read`: how it is read ({zerosMissing}; the worker's readOf).
  open(name, bytes, read = {}) {
    if (bytes.length <= COPY_SLICE) {
      return this.afterCopy(() => {
        const copy = bytes.slice();
        return this.request('open', { name, bytes: copy, read }, { transfer: [copy.buffer] });
      });
    }
    const copying = copyInSlices(bytes);
    const sent = this.afterCopy(() => copying).then((copy) => {
      if (this.copying === guard) this.copying = null;
      if (this.disposed) throw new CancelledError();
      return this.request('open', { name, bytes: copy, read }, { transfer: [copy.buffer] });
    });
    const guard = sent.catch(() => {});
    this.copying = guard;
    return sent;
  }

  // `context`: {file, output, alternatives} (shared/protocol.js).
  fill(options, onProgress, context) {
    return this.afterCopy(() => this.request('fill', { options, context }, { onProgress }));
  }

  // Decisions on the open file's last fill (one run with alternatives).
  review(decisions, context) {
    return this.afterCopy(() => this.request('review', { decisions, context }));
  }

  // A batch's summary.csv from its rows ({file, status, error, summaryLine?}).
  summary(rows) {
    return this.afterCopy(() => this.request('summary', { rows })).then((reply) => reply.csv);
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
