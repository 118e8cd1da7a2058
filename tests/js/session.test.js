// The single-file view's state machine (page/session.js) over a fake worker
// client: requests and the status they own, opening (refused, failed,
// replaced by a later file), filling, cancelling, a file opened during a
// fill, the engine stopping, accepting held gaps.
import { describe, expect, it } from 'vitest';
import { Session, filledText, openedText } from '../../web/src/page/session.js';
import { CancelledError, EngineStoppedError } from '../../web/src/shared/protocol.js';
import { MAX_FILE_BYTES } from '../../web/src/shared/messages.js';

const deferred = () => {
  let resolve;
  let reject;
  const promise = new Promise((ok, fail) => ((resolve = ok), (reject = fail)));
  return { promise, resolve, reject };
};
const tick = () => new Promise((resolve) => setTimeout(resolve, 0));

const trial = (gaps = [{ marker: 1, start: 2, end: 3, length: 2 }], warnings = []) => ({
  markers: ['A', 'B'],
  numFrames: 10,
  gaps,
  warnings,
});

// Each open and fill waits until the test answers it (calls[i].answer /
// .fail); cancel() rejects what is pending, as terminating the worker does.
class FakeClient {
  constructor({ onStopped }) {
    this.onStopped = onStopped;
    this.started = deferred();
    this.ready = this.started.promise;
    this.calls = [];
    this.cancels = 0;
  }
  call(type, args) {
    const d = deferred();
    const call = { type, ...args, answer: d.resolve, fail: d.reject, promise: d.promise };
    this.calls.push(call);
    return d.promise;
  }
  open(name, bytes) {
    return this.call('open', { name, bytes });
  }
  fill(options, onProgress, context) {
    return this.call('fill', { options, onProgress, context });
  }
  review(decisions, context) {
    return this.call('review', { decisions, context });
  }
  cancel() {
    this.cancels++;
    for (const c of this.calls.splice(0)) c.fail(new CancelledError());
  }
  last(type) {
    return [...this.calls].reverse().find((c) => c.type === type);
  }
}

function setup({ readFile = async (file) => file.bytes } = {}) {
  const log = { status: [], error: [], controls: [], progress: [], opened: [], filled: [], ready: [], opening: 0 };
  const session = new Session({
    createClient: (hooks) => new FakeClient(hooks),
    readFile,
    view: {
      status: (s) => log.status.push(s),
      error: (e) => log.error.push(e),
      controls: (c) => log.controls.push(c),
      progress: (p) => log.progress.push(p),
      ready: (d) => log.ready.push(d),
      opening: () => log.opening++,
      opened: (reply) => log.opened.push(reply),
      filled: (filled, options) => log.filled.push({ filled, options }),
    },
  });
  return { session, client: session.client, log };
}

const bytes = (n = 4) => new Uint8Array(n);
const fillReply = (filledCount = 1, unfilledCount = 0) => ({
  xyz: new Float64Array(60),
  report: { gaps: [], warnings: [], filledCount, unfilledCount },
  outputBytes: bytes(),
  extension: 'trc',
  fillMs: 12.34,
});

// Opens `name` and answers the open with a trial. -> the open's promise.
async function openAnswered(s, client, name = 't.trc', t = trial()) {
  const opening = s.openBytes(name, bytes());
  client.last('open').answer({ trial: t, skeleton: { edges: [] }, upAxis: 'y' });
  await opening;
}

describe('status texts', () => {
  it('opened and filled', () => {
    expect(openedText('t.trc', trial())).toBe('Opened t.trc: 1 gap in 1 marker. Choose a method and fill.');
    const two = trial([
      { marker: 0, start: 0, end: 0 },
      { marker: 0, start: 4, end: 5 },
      { marker: 1, start: 2, end: 2 },
    ]);
    expect(openedText('t.trc', two)).toBe('Opened t.trc: 3 gaps in 2 markers. Choose a method and fill.');
    expect(openedText('t.trc', trial([]))).toBe('Opened t.trc: no gaps.');
    expect(filledText(fillReply(3, 0))).toBe('Fill took 12 ms: 3 of 3 gaps filled');
    expect(filledText(fillReply(2, 1))).toBe('Fill took 12 ms: 1 of 3 gaps not filled, 2 filled');
    expect(filledText(fillReply(0, 0))).toBe('No gaps: nothing filled');
  });
});

describe('Session', () => {
  it('starts as request 0, busy; the engine ready gives the defaults and "Ready"', async () => {
    const { session, client, log } = setup();
    expect(session.status).toEqual({ request: 0, text: 'Open a trial to begin.', state: 'busy' });
    expect(session.controls).toEqual({ fill: false, cancel: false, download: false, accept: true });
    const started = session.start();
    client.started.resolve({ defaults: { maxExpectedErrorMm: 25 } });
    await started;
    expect(log.ready).toEqual([{ maxExpectedErrorMm: 25 }]);
    expect(session.defaults).toEqual({ maxExpectedErrorMm: 25 });
    expect(session.status).toMatchObject({ request: 0, state: 'done', text: /^Ready\./ });
  });

  it('an engine that cannot start says so', async () => {
    const { session, client } = setup();
    const started = session.start();
    client.started.reject(new Error('no wasm'));
    await started;
    expect(session.error).toEqual({ message: 'The fill engine could not start: no wasm', notice: false });
    expect(session.status).toMatchObject({ request: 0, state: 'error', text: 'The fill engine could not start.' });
  });

  it('"Ready" does not overwrite a request started before it', async () => {
    const { session, client } = setup();
    const started = session.start();
    session.openBytes('t.trc', bytes());
    client.started.resolve({ defaults: {} });
    await started;
    expect(session.status).toMatchObject({ request: 1, state: 'busy', text: 'Reading t.trc…' });
  });

  it('opens a file: a request, busy then done; the trial is drawn and can be filled', async () => {
    const { session, client, log } = setup();
    const opening = session.openBytes('t.trc', bytes());
    expect(session.status).toEqual({ request: 1, text: 'Reading t.trc…', state: 'busy' });
    expect(session.controls.fill).toBe(false);
    expect(log.opening).toBe(1);
    client.last('open').answer({ trial: trial(), skeleton: { edges: [] }, upAxis: 'y' });
    await opening;
    expect(log.opened.length).toBe(1);
    expect(session.trial.markers).toEqual(['A', 'B']);
    expect(session.status).toEqual({ request: 1, state: 'done', text: openedText('t.trc', trial()) });
    expect(session.controls).toEqual({ fill: true, cancel: false, download: false, accept: true });
    expect(session.error).toBe(null);
  });

  it("the reader's notes are a notice, once the file is open", async () => {
    const { session, client } = setup();
    await openAnswered(session, client, 'n.trc', trial(undefined, ['line 3: NumFrames says 9']));
    expect(session.error).toEqual({
      message: 'Opened "n.trc" with a note: line 3: NumFrames says 9.',
      notice: true,
    });
  });

  it('a file the reader refuses: its message, once; the trial before stays open', async () => {
    const { session, client } = setup();
    let opening = session.openBytes('p.png', bytes());
    client.last('open').fail(new Error('byte 1: a PNG image, not a marker file'));
    await opening;
    expect(session.error.message).toBe('Cannot read "p.png": byte 1: a PNG image, not a marker file.');
    expect(session.status).toEqual({ request: 1, state: 'error', text: 'Could not open p.png.' });
    expect(session.controls.fill).toBe(false);

    await openAnswered(session, client, 't.trc');
    opening = session.openBytes('e.trc', bytes());
    client.last('open').fail(new Error('empty file (0 bytes)'));
    await opening;
    expect(session.error.message).toBe('Cannot read "e.trc": empty file (0 bytes).');
    expect(session.status).toEqual({ request: 3, state: 'error', text: 'Could not open e.trc; still showing t.trc.' });
    expect(session.trial.markers).toEqual(['A', 'B']);
    expect(session.controls.fill).toBe(true);
  });

  it('a picked file over the limit is refused before it is read; a read that fails says why', async () => {
    const reads = [];
    const { session, client } = setup({
      readFile: async (file) => {
        reads.push(file.name);
        throw new Error('NotReadableError.');
      },
    });
    await session.openPicked({ name: 'huge.trc', size: MAX_FILE_BYTES + 1 });
    expect(reads).toEqual([]);
    expect(session.error.message).toMatch(/^"huge\.trc" is 200 MB, over the 200 MB limit\./);
    expect(session.status).toEqual({ request: 1, state: 'error', text: 'Could not open huge.trc.' });
    await session.openPicked({ name: 'gone.trc', size: 10 });
    expect(reads).toEqual(['gone.trc']);
    expect(session.error.message).toBe('Cannot read "gone.trc": the browser could not read it (NotReadableError).');
    expect(session.status).toMatchObject({ request: 2, state: 'error' });
    expect(client.calls).toEqual([]);
  });

  it('of two files opened one after the other, the later owns the status; the earlier shows nothing', async () => {
    const { session, client, log } = setup();
    const first = session.openBytes('first.trc', bytes());
    const second = session.openBytes('second.trc', bytes());
    const [a, b] = client.calls;
    b.answer({ trial: trial(), skeleton: { edges: [] }, upAxis: 'y' });
    await second;
    a.answer({ trial: trial([]), skeleton: { edges: [] }, upAxis: 'y' });
    await first;
    expect(log.opened.length).toBe(1);
    expect(session.file.name).toBe('second.trc');
    expect(session.status).toMatchObject({ request: 2, state: 'done', text: /^Opened second\.trc/ });
    // the worker last read first.trc: the next fill sends second.trc again
    expect(session.workerHasFile).toBe(false);
  });

  it('a fill: progress, then the result; its time on the status; download allowed', async () => {
    const { session, client, log } = setup();
    await openAnswered(session, client);
    const filling = session.fill({ method: 'linear' });
    expect(session.status).toEqual({ request: 2, state: 'busy', text: 'Filling…' });
    expect(session.controls).toEqual({ fill: false, cancel: true, download: false, accept: false });
    expect(session.progress.value).toBe(null);
    const call = client.last('fill');
    expect(call.options).toEqual({ method: 'linear' });
    call.onProgress({ done: 1, total: 2, marker: 'B' });
    expect(session.status.text).toBe('Filling… 50 % (B)');
    expect(session.progress).toEqual({ value: 1, max: 2 });
    call.answer(fillReply());
    await filling;
    expect(log.filled.map((f) => f.options)).toEqual([{ method: 'linear' }]);
    expect(session.filled.options).toEqual({ method: 'linear' });
    expect(session.status).toEqual({
      request: 2,
      state: 'done',
      text: 'Fill took 12 ms: 1 of 1 gaps filled',
      fillMs: 12.34,
    });
    expect(session.progress).toEqual({ value: 1, max: 1 });
    expect(session.controls).toEqual({ fill: true, cancel: false, download: true, accept: true });
  });

  it("a fill names the file and its output for the core's report, keeps the candidates' fills, and holds the report parsed", async () => {
    const { session, client } = setup();
    await openAnswered(session, client, 'walk.trc', { ...trial(), extension: 'c3d' });
    const filling = session.fill({ method: 'auto' });
    expect(client.last('fill').context).toEqual({ file: 'walk.trc', output: 'walk_filled.c3d', alternatives: true });
    client.last('fill').answer({ ...fillReply(), reportJson: '{"tool":"gapless","gaps":[{"first_frame":3}]}\n' });
    await filling;
    expect(session.filled.coreReport).toEqual({ tool: 'gapless', gaps: [{ first_frame: 3 }] });
  });

  it('a review: its own request; the reviewed fill is shown with the options of the fill', async () => {
    const { session, client, log } = setup();
    await openAnswered(session, client);
    expect(await session.review([{ gap: 0, action: 'reject' }])).toBe(undefined); // nothing filled yet
    expect(client.last('review')).toBe(undefined);
    const filling = session.fill({ method: 'auto' });
    client.last('fill').answer(fillReply());
    await filling;
    const decisions = [{ gap: 0, action: 'reject', why: 'swapped with C' }];
    const reviewing = session.review(decisions);
    expect(session.status).toEqual({ request: 3, state: 'busy', text: 'Applying the review…' });
    expect(session.controls).toMatchObject({ fill: false, accept: false });
    const call = client.last('review');
    expect(call.decisions).toEqual(decisions);
    expect(call.context).toMatchObject({ file: 't.trc', alternatives: true });
    call.answer({ ...fillReply(0, 1), reportJson: '{"gaps":[{"decision":"rejected"}]}', outputBytes: bytes(2) });
    await reviewing;
    expect(session.filled).toMatchObject({ options: { method: 'auto' }, fillMs: 12.34, decisions });
    expect(session.filled.coreReport).toEqual({ gaps: [{ decision: 'rejected' }] });
    expect(session.filled.outputBytes.length).toBe(2);
    expect(log.filled.at(-1).options).toEqual({ method: 'auto' });
    expect(session.status).toEqual({ request: 3, state: 'done', text: 'Review applied: 0 of 1 gaps filled' });
    // a review the core refuses says why, and the fill shown stays
    const again = session.review([{ gap: 7, action: 'reject' }]);
    client.last('review').fail(new Error('decision for gap 7: there are only 1 gaps'));
    await again;
    expect(session.error.message).toBe('Review failed: decision for gap 7: there are only 1 gaps');
    expect(session.filled.decisions).toEqual(decisions);
    expect(session.status).toMatchObject({ request: 4, state: 'error', text: 'Review failed.' });
  });

  it('a fill that fails says why; the open trial stays', async () => {
    const { session, client } = setup();
    await openAnswered(session, client);
    const filling = session.fill({ method: 'magic' });
    client.last('fill').fail(new Error('unknown method "magic"'));
    await filling;
    expect(session.error.message).toBe('Fill failed: unknown method "magic"');
    expect(session.status).toMatchObject({ request: 2, state: 'error', text: 'Fill failed.' });
    expect(session.progress.value).toBe(0);
    expect(session.controls.fill).toBe(true);
  });

  it('Cancel: the fill ends cancelled; the fresh worker is sent the file again by the next fill', async () => {
    const { session, client } = setup();
    await openAnswered(session, client);
    const filling = session.fill({ method: 'auto' });
    session.cancel();
    expect(session.controls.cancel).toBe(false);
    await filling;
    expect(client.cancels).toBe(1);
    expect(session.status).toEqual({ request: 2, state: 'cancelled', text: 'Fill cancelled.' });
    expect(session.error).toBe(null);
    expect(session.workerHasFile).toBe(false);
    const again = session.fill({ method: 'linear' });
    const reopen = client.last('open');
    expect(reopen.name).toBe('t.trc');
    reopen.answer({ trial: trial() });
    await tick();
    client.last('fill').answer(fillReply());
    await again;
    expect(session.status).toMatchObject({ request: 3, state: 'done' });
    // nothing runs: Cancel does nothing
    session.cancel();
    expect(client.cancels).toBe(1);
  });

  it('a file opened during a fill: the fill is stopped, the file shown, a notice says so once', async () => {
    const { session, client } = setup();
    await openAnswered(session, client, 'big.trc');
    const filling = session.fill({ method: 'auto' });
    const opening = session.openBytes('dropped.trc', bytes());
    expect(client.cancels).toBe(1);
    await filling;
    // the cancelled fill says nothing: the open owns the status
    expect(session.status).toEqual({ request: 3, state: 'busy', text: 'Reading dropped.trc…' });
    expect(session.controls.fill).toBe(false);
    client.last('open').answer({ trial: trial(), skeleton: { edges: [] }, upAxis: 'y' });
    await opening;
    expect(session.file.name).toBe('dropped.trc');
    expect(session.error).toEqual({
      message: 'The fill of "big.trc" was stopped because "dropped.trc" was opened; nothing from it was kept.',
      notice: true,
    });
    expect(session.status).toMatchObject({ request: 3, state: 'done', text: /^Opened dropped\.trc/ });
    expect(session.controls).toEqual({ fill: true, cancel: false, download: false, accept: true });
  });

  it('the engine stopping during a fill fails it with the reason; when idle the status notes the restart', async () => {
    const { session, client } = setup();
    await openAnswered(session, client);
    const filling = session.fill({ method: 'auto' });
    const oom = new EngineStoppedError('out of memory', { outOfMemory: true });
    client.last('fill').fail(oom);
    client.onStopped(oom);
    await filling;
    expect(session.status).toMatchObject({ request: 2, state: 'error', text: 'Fill failed: out of memory.' });
    expect(session.error.message).toMatch(/^The fill engine stopped: out of memory\. It was restarted/);
    expect(session.workerHasFile).toBe(false);

    client.onStopped(new EngineStoppedError('simulated crash'));
    expect(session.status).toEqual({ request: 2, state: 'error', text: 'The fill engine was restarted.' });
    expect(session.error.message).toBe(
      'The fill engine stopped: simulated crash. A fresh one was started and your file is still open; you can fill again.',
    );
  });

  it('Accept re-runs the last fill with every gap accepted so far; Fill keeps them', async () => {
    const { session, client } = setup();
    await openAnswered(session, client);
    let filling = session.fill({ method: 'auto', maxExpectedErrorMm: 0.3 });
    client.last('fill').answer(fillReply(0, 2));
    await filling;
    expect(session.limitOf(session.filled.options)).toBe(0.3);
    filling = session.acceptGap('B', 2);
    expect(client.last('fill').options).toEqual({
      method: 'auto',
      maxExpectedErrorMm: 0.3,
      accept: [{ marker: 'B', start: 2 }],
    });
    // a fill runs: nothing more is accepted meanwhile
    expect(session.acceptGap('A', 5)).toBe(undefined);
    client.last('fill').answer(fillReply(1, 1));
    await filling;
    expect(session.isAccepted('B', 2)).toBe(true);
    filling = session.acceptGap('A', 5);
    expect(client.last('fill').options.accept).toEqual([
      { marker: 'B', start: 2 },
      { marker: 'A', start: 5 },
    ]);
    client.last('fill').answer(fillReply(2, 0));
    await filling;
    filling = session.fillWith({ method: 'auto' });
    expect(client.last('fill').options).toEqual({
      method: 'auto',
      accept: [
        { marker: 'B', start: 2 },
        { marker: 'A', start: 5 },
      ],
    });
    client.last('fill').answer(fillReply(2, 0));
    await filling;
    // a new file forgets them
    await openAnswered(session, client, 'u.trc');
    expect(session.accepted).toEqual([]);
    expect(session.filled).toBe(null);
  });

  it("the limit and self-validation of a fill: its options, else the core's defaults", () => {
    const { session } = setup();
    session.defaults = { maxExpectedErrorMm: 25, validate: true };
    expect(session.limitOf({ method: 'auto' })).toBe(25);
    expect(session.limitOf({ method: 'auto', maxExpectedErrorMm: 4 })).toBe(4);
    expect(session.validated({ method: 'auto', validate: false })).toBe(true);
    expect(session.validated({ method: 'pca' })).toBe(true);
    expect(session.validated({ method: 'pca', validate: false })).toBe(false);
    session.defaults = {};
    expect(session.validated({ method: 'pca' })).toBe(false);
    expect(session.limitOf({ method: 'auto' })).toBe(undefined);
  });

  it('every request gets the next number, batches included', () => {
    const { session } = setup();
    expect(session.nextRequest()).toBe(1);
    session.openBytes('t.trc', bytes());
    expect(session.status.request).toBe(2);
    expect(session.nextRequest()).toBe(3);
  });
});
