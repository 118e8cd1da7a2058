// The worker protocol without a Worker: the handler with a fake engine, and
// the page-side client over a fake worker that runs the same handler.
import { describe, expect, it, vi } from 'vitest';
import { CancelledError, EngineStoppedError } from '../../web/src/shared/protocol.js';
import { createHandler, isFatalError } from '../../web/src/worker/handler.js';
import { GaplessClient } from '../../web/src/page/worker-client.js';

// 3 markers x 4 frames; marker 2 missing in frames 1..2.
function fakeTrial() {
  const m = 3;
  const n = 4;
  const xyz = new Float64Array(m * n * 3).map((_, i) => i);
  for (const f of [1, 2]) xyz.fill(NaN, (f * m + 2) * 3, (f * m + 3) * 3);
  return {
    ok: true,
    markers: ['LASI', 'RASI', 'LPSI'],
    rate: 100,
    units: 'mm',
    format: 'trc',
    extension: 'trc',
    numFrames: n,
    frameNumbers: new Float64Array([1, 2, 3, 4]),
    times: new Float64Array([0, 0.01, 0.02, 0.03]),
    xyz,
    gaps: [{ marker: 2, start: 1, end: 2, length: 2 }],
    missingFraction: 2 / 12,
    warnings: [],
  };
}

function fakeEngine() {
  let handles = 0;
  const open = new Set();
  return {
    version: () => 'test',
    openHandles: open,
    open: vi.fn((bytes) => {
      if (new TextDecoder().decode(bytes).startsWith('bad')) throw new Error('line 1: not a TRC header');
      const handle = ++handles;
      open.add(handle);
      return { ...fakeTrial(), handle, text: new TextDecoder().decode(bytes) };
    }),
    close: vi.fn((handle) => open.delete(handle)),
    fillOpened: vi.fn((handle, options, progress) => {
      if (!open.has(handle)) throw new Error(`no open trial with handle ${handle}`);
      if (options.method === 'boom') throw new Error('unknown method "boom"');
      progress(1, 2, 'LPSI');
      progress(2, 2, 'RASI');
      const xyz = fakeTrial().xyz.map((v) => (Number.isNaN(v) ? 7 : v));
      return {
        ok: true,
        xyz,
        report: {
          gaps: [{ marker: 2, start: 1, end: 2, method: 'pca', filled: true, reason: '' }],
          warnings: [],
          filledCount: 1,
          unfilledCount: 0,
        },
        reportJson: '{"tool":"gapless","file":"a.trc","gaps":[]}\n',
        summaryLine: '"a.trc",3,4,1,1,0,0.5,mm,done,"LPSI 2-3",""\n',
        output: new TextEncoder().encode('filled text'),
        extension: 'trc',
        timings: { parseMs: 1, fillMs: 2, writeMs: 3 },
      };
    }),
    review: vi.fn((handle, decisions) => {
      if (!open.has(handle)) throw new Error(`no filled trial with handle ${handle}`);
      const gaps = decisions.map((d) => ({
        marker: 2,
        start: 1,
        end: 2,
        method: 'pca',
        filled: d.action !== 'reject',
      }));
      return {
        ok: true,
        xyz: fakeTrial().xyz,
        report: { gaps, warnings: [], filledCount: 0, unfilledCount: 1 },
        reportJson: '{"tool":"gapless","gaps":[{"decided_by":"user","decision":"rejected"}]}\n',
        summaryLine: '"a.trc",3,4,1,0,1,,mm,done,"",""\n',
        output: new TextEncoder().encode('reviewed text'),
        extension: 'trc',
      };
    }),
    summaryHeader: () =>
      'file,markers,frames,gaps,filled,not_filled,expected_error_mm,units,status,filled_ranges,error\n',
    summaryLine: vi.fn((row) => `"${row.file}",,,,,,,,${row.status},"","${row.error}"\n`),
  };
}

function collect() {
  const sent = [];
  const post = (msg, transfer = []) => sent.push({ msg, transfer });
  return { sent, post };
}

const bytes = (s) => new TextEncoder().encode(s);

describe('createHandler (worker side)', () => {
  it('init replies ready with the module version', async () => {
    const handle = createHandler(async () => fakeEngine());
    const { sent, post } = collect();
    await handle({ id: 1, type: 'init' }, post);
    expect(sent[0].msg).toEqual({ id: 1, type: 'ready', version: 'test', defaults: {} });
  });

  it("init carries the core's option defaults", async () => {
    const handle = createHandler(async () => ({ ...fakeEngine(), defaults: () => ({ maxExpectedErrorMm: 25 }) }));
    const { sent, post } = collect();
    await handle({ id: 1, type: 'init' }, post);
    expect(sent[0].msg.defaults).toEqual({ maxExpectedErrorMm: 25 });
  });

  it('open replies with the trial, a skeleton and an up axis, transferring the arrays', async () => {
    const handle = createHandler(async () => fakeEngine());
    const { sent, post } = collect();
    await handle({ id: 2, type: 'open', name: 'a.trc', bytes: bytes('PathFileType') }, post);
    const { msg, transfer } = sent[0];
    expect(msg.type).toBe('opened');
    expect(msg.trial.markers).toEqual(['LASI', 'RASI', 'LPSI']);
    expect(msg.skeleton.edges.length).toBeGreaterThan(0);
    expect(['y', 'z']).toContain(msg.upAxis);
    expect(transfer).toContain(msg.trial.xyz.buffer);
  });

  it('fill streams progress per gapped marker, then the result with the time taken', async () => {
    const engine = fakeEngine();
    const handle = createHandler(async () => engine);
    const { sent, post } = collect();
    await handle({ id: 1, type: 'open', name: 'a.trc', bytes: bytes('PathFileType') }, post);
    await handle({ id: 2, type: 'fill', options: { method: 'pca' } }, post);
    const replies = sent.slice(1).map((s) => s.msg);
    expect(replies.map((r) => r.type)).toEqual(['progress', 'progress', 'filled']);
    expect(replies[0]).toEqual({ id: 2, type: 'progress', done: 1, total: 2, marker: 'LPSI' });
    const filled = replies[2];
    expect(new TextDecoder().decode(filled.outputBytes)).toBe('filled text');
    expect(filled.fillMs).toBeGreaterThanOrEqual(0);
    expect(filled.report.filledCount).toBe(1);
    expect(sent[3].transfer).toContain(filled.xyz.buffer);
    // the worker kept the opened trial: the fill used its handle
    expect(engine.fillOpened.mock.calls[0][0]).toBe(1);
    expect(engine.open).toHaveBeenCalledTimes(1);
  });

  it("fill passes the page's context (else the open file's name) and replies with the core's report and summary line", async () => {
    const engine = fakeEngine();
    const handle = createHandler(async () => engine);
    const { sent, post } = collect();
    await handle({ id: 1, type: 'open', name: 'walk.trc', bytes: bytes('PathFileType') }, post);
    await handle({ id: 2, type: 'fill', options: {} }, post);
    // (and how the open file was read, for its training trials)
    expect(engine.fillOpened.mock.calls[0][3]).toEqual({
      file: 'walk.trc',
      output: '',
      alternatives: false,
      read: { zerosMissing: false },
    });
    const context = { file: 'lab/walk.trc', output: 'walk_filled.trc', alternatives: true };
    await handle({ id: 3, type: 'fill', options: {}, context }, post);
    expect(engine.fillOpened.mock.calls[1][3]).toEqual({ ...context, read: { zerosMissing: false } });
    const filled = sent.at(-1).msg;
    expect(filled.type).toBe('filled');
    expect(filled.reportJson).toBe('{"tool":"gapless","file":"a.trc","gaps":[]}\n');
    expect(filled.summaryLine).toBe('"a.trc",3,4,1,1,0,0.5,mm,done,"LPSI 2-3",""\n');
    expect(filled.summaryHeader).toMatch(/^file,markers,frames,gaps,/);
  });

  it("review applies the decisions to the open file's last fill, with the context", async () => {
    const engine = fakeEngine();
    const handle = createHandler(async () => engine);
    const { sent, post } = collect();
    await handle({ id: 1, type: 'review', decisions: [] }, post);
    expect(sent[0].msg).toEqual({ id: 1, type: 'error', message: 'no file is open' });
    await handle({ id: 2, type: 'open', name: 'a.trc', bytes: bytes('PathFileType') }, post);
    await handle({ id: 3, type: 'fill', options: {}, context: { alternatives: true } }, post);
    const decisions = [{ gap: 0, action: 'reject', why: 'a marker swap' }];
    await handle({ id: 4, type: 'review', decisions, context: { output: 'a_filled.trc' } }, post);
    expect(engine.review.mock.calls[0]).toEqual([
      1,
      decisions,
      { file: 'a.trc', output: 'a_filled.trc', alternatives: false, read: { zerosMissing: false } },
    ]);
    const { msg, transfer } = sent.at(-1);
    expect(msg.type).toBe('reviewed');
    expect(new TextDecoder().decode(msg.outputBytes)).toBe('reviewed text');
    expect(JSON.parse(msg.reportJson).gaps[0]).toEqual({ decided_by: 'user', decision: 'rejected' });
    expect(msg.summaryLine).toMatch(/^"a\.trc",/);
    expect(transfer).toContain(msg.xyz.buffer);
  });

  it("summary: the core's header, each filled file's own line, the core's line for the others", async () => {
    const engine = fakeEngine();
    const handle = createHandler(async () => engine);
    const { sent, post } = collect();
    const rows = [
      { file: 'a.trc', status: 'done', summaryLine: '"a.trc",3,4,1,1,0,0.5,mm,done,"LPSI 2-3",""\n' },
      { file: 'b.trc', status: 'failed', error: 'line 1: not a TRC header' },
      { file: 'c.trc', status: 'cancelled' },
    ];
    await handle({ id: 1, type: 'summary', rows }, post);
    expect(sent[0].msg).toEqual({
      id: 1,
      type: 'summarized',
      csv:
        'file,markers,frames,gaps,filled,not_filled,expected_error_mm,units,status,filled_ranges,error\n' +
        '"a.trc",3,4,1,1,0,0.5,mm,done,"LPSI 2-3",""\n' +
        '"b.trc",,,,,,,,failed,"","line 1: not a TRC header"\n' +
        '"c.trc",,,,,,,,cancelled,"",""\n',
    });
    expect(engine.summaryLine.mock.calls.map((c) => c[0])).toEqual([
      { file: 'b.trc', status: 'failed', error: 'line 1: not a TRC header' },
      { file: 'c.trc', status: 'cancelled', error: '' },
    ]);
  });

  it('errors become error replies with the message', async () => {
    const handle = createHandler(async () => fakeEngine());
    const { sent, post } = collect();
    await handle({ id: 1, type: 'fill', options: {} }, post);
    expect(sent[0].msg).toEqual({ id: 1, type: 'error', message: 'no file is open' });
    await handle({ id: 2, type: 'open', name: 'x', bytes: bytes('bad') }, post);
    expect(sent[1].msg).toEqual({ id: 2, type: 'error', message: 'line 1: not a TRC header' });
    // a good file, then a bad one: the bad one closes the good one
    await handle({ id: 20, type: 'open', name: 'a', bytes: bytes('PathFileType') }, post);
    await handle({ id: 21, type: 'open', name: 'x', bytes: bytes('bad') }, post);
    await handle({ id: 22, type: 'fill', options: {} }, post);
    expect(sent.at(-1).msg).toEqual({ id: 22, type: 'error', message: 'no file is open' });
  });

  it('opening another file closes the previous trial', async () => {
    const engine = fakeEngine();
    const handle = createHandler(async () => engine);
    const { sent, post } = collect();
    await handle({ id: 1, type: 'open', name: 'a', bytes: bytes('PathFileType a') }, post);
    await handle({ id: 2, type: 'open', name: 'b', bytes: bytes('PathFileType b') }, post);
    expect(engine.close).toHaveBeenCalledWith(1);
    expect([...engine.openHandles]).toEqual([2]);
    await handle({ id: 3, type: 'open', name: 'x', bytes: bytes('PathFileType') }, post);
    await handle({ id: 4, type: 'fill', options: { method: 'boom' } }, post);
    expect(sent.at(-1).msg).toEqual({ id: 4, type: 'error', message: 'unknown method "boom"' });
    await handle({ id: 5, type: 'nope' }, post);
    expect(sent.at(-1).msg.message).toMatch(/unknown request type/);
  });

  it('a failing engine load is reported on every request', async () => {
    const handle = createHandler(async () => {
      throw new Error('wasm: CompileError');
    });
    const { sent, post } = collect();
    await handle({ id: 1, type: 'init' }, post);
    expect(sent[0].msg).toEqual({ id: 1, type: 'error', message: 'wasm: CompileError' });
  });
});

// A Worker stand-in that runs the real handler asynchronously.
class FakeWorker {
  static instances = [];
  constructor(engine = fakeEngine(), { slowFill = false } = {}) {
    this.handle = createHandler(async () => engine);
    this.slowFill = slowFill;
    this.terminated = false;
    FakeWorker.instances.push(this);
  }
  postMessage(msg) {
    if (this.terminated) return;
    if (msg.type === 'fill' && this.slowFill) return; // never answers: a long fill
    setTimeout(
      () => this.handle(structuredClone(msg), (reply) => !this.terminated && this.onmessage?.({ data: reply })),
      0,
    );
  }
  terminate() {
    this.terminated = true;
  }
}

describe('GaplessClient (page side)', () => {
  it('opens and fills, routing progress to the caller', async () => {
    const client = new GaplessClient(() => new FakeWorker());
    await client.ready;
    const opened = await client.open('a.trc', bytes('PathFileType'));
    expect(opened.trial.numFrames).toBe(4);
    const progress = [];
    const filled = await client.fill({ method: 'pca' }, (p) => progress.push(`${p.done}/${p.total} ${p.marker}`));
    expect(progress).toEqual(['1/2 LPSI', '2/2 RASI']);
    expect(filled.type).toBe('filled');
    client.dispose();
  });

  it('sends the context with a fill, reviews, and asks for a summary', async () => {
    const engine = fakeEngine();
    const client = new GaplessClient(() => new FakeWorker(engine));
    await client.open('a.trc', bytes('PathFileType'));
    await client.fill({}, null, { file: 'a.trc', output: 'a_filled.trc', alternatives: true });
    expect(engine.fillOpened.mock.calls[0][3]).toEqual({
      file: 'a.trc',
      output: 'a_filled.trc',
      alternatives: true,
      read: { zerosMissing: false },
    });
    // "0, 0, 0 is a gap": the worker reads the file so, and its training trials
    await client.open('z.trc', bytes('PathFileType'), { zerosMissing: true });
    expect(engine.open.mock.calls.at(-1)[1]).toEqual({ zerosMissing: true });
    await client.fill({}, null, {});
    expect(engine.fillOpened.mock.calls.at(-1)[3].read).toEqual({ zerosMissing: true });
    const reviewed = await client.review([{ gap: 0, action: 'reject' }]);
    expect(reviewed.type).toBe('reviewed');
    expect(await client.summary([{ file: 'x.trc', status: 'cancelled' }])).toBe(
      `${engine.summaryHeader()}"x.trc",,,,,,,,cancelled,"",""\n`,
    );
    client.dispose();
  });

  it("rejects with the worker's message", async () => {
    const client = new GaplessClient(() => new FakeWorker());
    await expect(client.open('x', bytes('bad'))).rejects.toThrow('line 1: not a TRC header');
    client.dispose();
  });

  it('cancel terminates the worker, rejects the pending fill and starts a fresh worker', async () => {
    FakeWorker.instances = [];
    const client = new GaplessClient(() => new FakeWorker(fakeEngine(), { slowFill: true }));
    await client.open('a.trc', bytes('PathFileType'));
    const pending = client.fill({});
    client.cancel();
    await expect(pending).rejects.toBeInstanceOf(CancelledError);
    expect(FakeWorker.instances.length).toBe(2);
    expect(FakeWorker.instances[0].terminated).toBe(true);
    expect(FakeWorker.instances[1].terminated).toBe(false);
    await client.ready; // the new worker answers
    client.dispose();
  });

  it('keeps its own copy of the bytes (they can be sent again after a respawn)', async () => {
    const client = new GaplessClient(() => new FakeWorker());
    const data = bytes('PathFileType');
    await client.open('a.trc', data);
    expect(new TextDecoder().decode(data)).toBe('PathFileType');
    client.dispose();
  });

  it('a worker that fails to start rejects what is pending', async () => {
    const client = new GaplessClient(() => ({
      postMessage() {
        setTimeout(() => this.onerror?.({ message: 'SyntaxError in worker.js' }), 0);
      },
      terminate() {},
    }));
    await expect(client.ready).rejects.toThrow('worker failed: SyntaxError in worker.js');
  });
});

describe('an engine that breaks or a worker that dies', () => {
  it('the worker marks traps, aborts and out-of-memory errors fatal', async () => {
    expect(isFatalError(new WebAssembly.RuntimeError('unreachable'))).toBe(true);
    expect(isFatalError(new Error('Aborted(OOM)'))).toBe(true);
    expect(isFatalError(new Error('out of memory (the trial is too large for this browser tab)'))).toBe(true);
    expect(isFatalError(new RangeError('Array buffer allocation failed'))).toBe(true);
    expect(isFatalError(new Error('line 3: the header ends early'))).toBe(false);
    const engine = fakeEngine();
    engine.fillOpened = () => {
      throw new Error('out of memory (the trial is too large for this browser tab)');
    };
    const handle = createHandler(async () => engine);
    const { sent, post } = collect();
    await handle({ id: 1, type: 'open', name: 'a', bytes: bytes('PathFileType') }, post);
    await handle({ id: 2, type: 'fill', options: {} }, post);
    expect(sent.at(-1).msg).toEqual({
      id: 2,
      type: 'error',
      message: 'out of memory (the trial is too large for this browser tab)',
      fatal: true,
    });
  });

  it('a fatal reply rejects with EngineStoppedError, replaces the worker, and the next fill works', async () => {
    FakeWorker.instances = [];
    let first = true;
    const stopped = [];
    const client = new GaplessClient(
      () => {
        const engine = fakeEngine();
        if (first) {
          first = false;
          engine.fillOpened = () => {
            throw new Error('out of memory (the trial is too large for this browser tab)');
          };
        }
        return new FakeWorker(engine);
      },
      { onStopped: (e) => stopped.push(e) },
    );
    await client.open('a.trc', bytes('PathFileType'));
    const error = await client.fill({}).catch((e) => e);
    expect(error).toBeInstanceOf(EngineStoppedError);
    expect(error.outOfMemory).toBe(true);
    expect(error.message).toBe('out of memory (the trial is too large for this browser tab)');
    expect(stopped).toEqual([error]);
    expect(FakeWorker.instances.length).toBe(2);
    expect(FakeWorker.instances[0].terminated).toBe(true);
    // the fresh worker has no file: the page sends it again, then fills
    await expect(client.fill({})).rejects.toThrow('no file is open');
    await client.open('a.trc', bytes('PathFileType'));
    expect((await client.fill({})).type).toBe('filled');
    client.dispose();
  });

  it('a started worker that dies (onerror) mid-fill: the fill rejects, a fresh worker fills', async () => {
    FakeWorker.instances = [];
    let n = 0;
    const stopped = [];
    const client = new GaplessClient(() => new FakeWorker(fakeEngine(), { slowFill: n++ === 0 }), {
      onStopped: (e) => stopped.push(e.message),
    });
    await client.ready;
    await client.open('a.trc', bytes('PathFileType'));
    const pending = client.fill({});
    const dead = FakeWorker.instances[0];
    dead.onerror({ message: 'Uncaught Error: simulated crash', preventDefault() {} });
    const error = await pending.catch((e) => e);
    expect(error).toBeInstanceOf(EngineStoppedError);
    expect(error.message).toBe('Uncaught Error: simulated crash');
    expect(error.outOfMemory).toBe(false);
    expect(stopped).toEqual(['Uncaught Error: simulated crash']);
    expect(dead.terminated).toBe(true);
    // late events from the dead worker are ignored
    dead.onerror({ message: 'again' });
    expect(FakeWorker.instances.length).toBe(2);
    await client.ready;
    await client.open('a.trc', bytes('PathFileType'));
    expect((await client.fill({})).report.filledCount).toBe(1);
    client.dispose();
  });

  it('a worker that never started is not respawned (no restart loop)', async () => {
    let created = 0;
    const client = new GaplessClient(() => {
      created++;
      return {
        postMessage() {
          setTimeout(() => this.onerror?.({ message: 'SyntaxError in worker.js' }), 0);
        },
        terminate() {},
      };
    });
    await expect(client.ready).rejects.toThrow('worker failed: SyntaxError in worker.js');
    expect(created).toBe(1);
  });
});
