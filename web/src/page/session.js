// The single-file view's requests, without the DOM: opening a file (picked,
// dropped, given as bytes, or the example), filling it, cancelling, the
// engine stopping. The page (main.js) draws what this decides through the
// `view` callbacks; Vitest drives it with a fake client.
//
// Every open, fill and batch is a request with its own number (one counter
// for the page). The status says which request its text belongs to
// (`request`; 0 is the engine starting) and how far that request got
// (`state`: busy, done, error, cancelled), so whoever waits for "the request
// after the one I saw, finished" is never answered by the text of the one
// before. A request that a later one has replaced can no longer write the
// status.
import { CancelledError, EngineStoppedError } from '../shared/protocol.js';
import { describeReadError } from '../shared/filetype.js';
import {
  abandonedFillMessage,
  engineStoppedMessage,
  fileTooLargeMessage,
  fillProgressText,
  readerNotesMessage,
} from '../shared/messages.js';
import { filledName } from '../shared/names.js';
import { filledText, openedText, parseReport } from './session-results.js';
import { applyReview } from './session-review.js';

export { filledText, openedText, reviewedText } from './session-results.js';

const NO_VIEW = {
  status() {}, // ({request, text, state, fillMs})
  error() {}, // ({message, notice}) or null
  controls() {}, // ({fill, cancel, download, accept}): which may be used
  progress() {}, // ({value, max}); value null: under way, how far unknown
  ready() {}, // (defaults): the core's option defaults
  opening() {}, // a file is about to be opened (stop playback)
  opened() {}, // (reply): draw the trial (session.trial is set)
  filled() {}, // (filled, options): draw the fill (session.filled is set)
};

export class Session {
  // createClient({onStopped}) -> a GaplessClient (worker-client.js); readFile(file)
  // -> its bytes (files.js readFileBytes); view: as NO_VIEW, any may be left
  // out.
  constructor({ createClient, readFile, view = {} }) {
    this.view = { ...NO_VIEW, ...view };
    this.readFile = readFile;
    this.file = null; // {name, bytes}
    this.read = { zerosMissing: false }; // how files are read (the worker's readOf)
    this.trial = null; // the open reply's trial (original xyz, NaN = missing)
    this.skeleton = null;
    this.filled = null; // the fill (or review) reply, with its options and coreReport (its reportJson, parsed)
    this.accepted = []; // gaps held over the limit the user accepted: [{marker: name, start}]
    this.defaults = {}; // the core's option defaults (the module's defaults())
    this.busy = false; // a fill runs
    this.cancelling = false;
    this.opening = false; // a file is being read: no fill meanwhile
    this.abandoned = false; // the running fill was stopped because another file was opened
    this.workerHasFile = false;
    this.status = { request: 0, text: 'Open a trial to begin.', state: 'busy' };
    this.error = null;
    this.progress = { value: 0, max: 1 };
    this.lastRequest = 0;
    this.openingRequest = 0; // the request whose file the worker is reading
    // A worker that dies or whose engine breaks is replaced by the client;
    // the new one has no file until the next fill sends it again.
    this.client = createClient({ onStopped: (error) => this.engineStopped(error) });
  }

  // Resolves once the engine has started (or failed to).
  start() {
    return this.client.ready.then(
      (reply) => {
        this.defaults = (reply && reply.defaults) || {};
        this.view.ready(this.defaults);
        this.setStatus(0, 'Ready. Open a trial (TRC, C3D, CSV or TSV) to begin.', 'done');
      },
      (e) => {
        if (e instanceof CancelledError) return;
        this.showError(`The fill engine could not start: ${e.message}`);
        this.setStatus(0, 'The fill engine could not start.', 'error');
      },
    );
  }

  // ---------- requests and the status

  nextRequest() {
    return ++this.lastRequest;
  }

  isCurrent(request) {
    return request === this.status.request;
  }

  // Starts a request that owns the status, busy with `text`. -> its number.
  beginStatus(text) {
    this.writeStatus(this.nextRequest(), text, 'busy');
    return this.status.request;
  }

  // The status of `request`, if it still owns the status.
  setStatus(request, text, state = 'busy', fillMs) {
    if (this.isCurrent(request)) this.writeStatus(request, text, state, fillMs);
  }

  // New text for the request shown, which keeps its number and state.
  noteStatus(text) {
    this.writeStatus(this.status.request, text, this.status.state || 'done');
  }

  writeStatus(request, text, state, fillMs) {
    this.status = fillMs === undefined ? { request, text, state } : { request, text, state, fillMs };
    this.view.status(this.status);
  }

  // `notice`: not a failure, but something the user must know.
  showError(message, { notice = false } = {}) {
    this.error = { message, notice };
    this.view.error(this.error);
  }

  clearError() {
    this.error = null;
    this.view.error(null);
  }

  setProgress(value, max = this.progress.max) {
    this.progress = { value, max };
    this.view.progress(this.progress);
  }

  get controls() {
    return {
      fill: !!this.trial && !this.busy && !this.opening,
      cancel: this.busy && !this.cancelling,
      download: !!this.filled,
      accept: !this.busy,
    };
  }

  changed() {
    this.view.controls(this.controls);
  }

  // ---------- opening a file

  couldNotOpen(name) {
    return this.trial ? `Could not open ${name}; still showing ${this.file.name}.` : `Could not open ${name}.`;
  }

  // Refused before the worker sees it (the size, a read that failed): says
  // why and keeps the open trial.
  refuse(request, name, message) {
    if (!this.isCurrent(request)) return;
    this.showError(message);
    this.setStatus(request, this.couldNotOpen(name), 'error');
  }

  // A File from the picker or a drop: its size is checked before its bytes
  // are read into memory. The request starts at once, before the read.
  async openPicked(file) {
    const request = this.beginStatus(`Reading ${file.name}…`);
    this.clearError();
    const tooLarge = fileTooLargeMessage(file.name, file.size);
    if (tooLarge) return this.refuse(request, file.name, tooLarge);
    let bytes;
    try {
      bytes = await this.readFile(file);
    } catch (e) {
      const why = String((e && e.message) || e).replace(/[.\s]+$/, '');
      return this.refuse(request, file.name, describeReadError(file.name, `the browser could not read it (${why})`));
    }
    // Another file was picked while this one was read: that one counts.
    if (!this.isCurrent(request)) return;
    return this.openBytes(file.name, bytes, request);
  }

  // The example: `load(url)` resolves to its bytes.
  async openExample(example, load) {
    const request = this.beginStatus(`Loading the example (${example.name})…`);
    this.clearError();
    let bytes;
    try {
      bytes = await load(example.url);
    } catch (e) {
      if (!this.isCurrent(request)) return;
      this.showError(`Could not load the example: ${e.message}`);
      this.setStatus(request, 'Example unavailable.', 'error');
      return;
    }
    return this.openBytes(example.name, bytes, request);
  }

  async openBytes(name, bytes, request = this.beginStatus(`Reading ${name}…`)) {
    if (!this.isCurrent(request)) return;
    this.clearError();
    this.view.opening();
    const tooLarge = fileTooLargeMessage(name, bytes.length);
    if (tooLarge) return this.refuse(request, name, tooLarge);
    // A fill still running belongs to the old file: stop it first.
    const abandoned = this.busy ? this.file.name : null;
    if (abandoned) {
      this.abandoned = true;
      this.client.cancel();
    }
    this.setStatus(request, `Reading ${name}…`);
    this.opening = true;
    this.openingRequest = request;
    this.changed();
    try {
      const reply = await this.client.open(name, bytes, this.read);
      // A later request (another file) replaced this one: the worker's file
      // is not the page's any more, and nothing of this one is shown.
      if (!this.isCurrent(request)) {
        this.workerHasFile = false;
        return;
      }
      this.file = { name, bytes };
      this.workerHasFile = true;
      this.trial = reply.trial;
      this.skeleton = reply.skeleton;
      this.filled = null;
      this.accepted = [];
      this.setProgress(0);
      if (reply.trial.warnings.length) console.info('reader notes:', reply.trial.warnings);
      this.view.opened(reply);
      const notes = [
        abandoned && abandonedFillMessage(abandoned, name),
        readerNotesMessage(name, reply.trial.warnings),
      ];
      if (notes.some(Boolean)) this.showError(notes.filter(Boolean).join(' '), { notice: true });
      this.setStatus(request, openedText(name, reply.trial), 'done');
    } catch (e) {
      if (e instanceof CancelledError) return;
      this.workerHasFile = false;
      if (!this.isCurrent(request)) return;
      const message =
        e instanceof EngineStoppedError
          ? engineStoppedMessage(e, { fileOpen: !!this.trial })
          : describeReadError(name, e.message);
      const first = abandoned ? `${abandonedFillMessage(abandoned, name)} ` : '';
      this.showError(first + message);
      this.setStatus(request, this.couldNotOpen(name), 'error');
    } finally {
      // (a later file being opened keeps the fill off)
      if (this.openingRequest === request) this.opening = false;
      this.changed();
    }
  }

  // "0, 0, 0 is a gap" (the CLI's --zeros-missing): files are read that way
  // from now on, and the open file is read again (a fill of it is stopped:
  // its gaps are not the file's any more).
  setZerosMissing(on) {
    if (this.read.zerosMissing === !!on) return;
    this.read = { ...this.read, zerosMissing: !!on };
    if (this.file) return this.openBytes(this.file.name, this.file.bytes);
  }

  // ---------- fill / cancel

  isAccepted(name, start) {
    return this.accepted.some((a) => a.marker === name && a.start === start);
  }

  // The ceiling (mm) a fill ran with: its option, else the core's default.
  limitOf(options) {
    const x = options && options.maxExpectedErrorMm;
    return Number.isFinite(x) ? x : this.defaults.maxExpectedErrorMm;
  }

  // Whether a fill with `options` self-validated.
  validated(options) {
    return options.method === 'auto' || (options.validate ?? this.defaults.validate) === true;
  }

  // The Fill button: the form's options, with the gaps accepted so far.
  fillWith(formOptions) {
    const accept = this.accepted.map((a) => ({ ...a }));
    return this.fill(accept.length ? { ...formOptions, accept } : formOptions);
  }

  // Accepts a held gap: the last fill again, with the same options and every
  // gap accepted so far.
  acceptGap(name, start) {
    if (!this.filled || this.busy) return;
    const accept = this.accepted.map((a) => ({ ...a }));
    if (!this.isAccepted(name, start)) accept.push({ marker: name, start });
    return this.fill({ ...this.filled.options, accept });
  }

  // What names the open file in the core's report and summary line; a
  // single-file fill keeps every candidate's fill, for a later review.
  context() {
    const extension = this.trial && this.trial.extension;
    return {
      file: this.file.name,
      output: extension ? filledName(this.file.name, extension) : '',
      alternatives: true,
    };
  }

  async fill(options) {
    if (!this.trial || this.busy) return;
    this.clearError();
    this.busy = true;
    this.cancelling = false;
    this.changed();
    this.setProgress(null); // under way; how far is known at the first marker
    let request = this.beginStatus('Filling…');
    const started = performance.now();
    // A file refused while this fill runs takes the status for its error;
    // the fill's next message takes it back, as a new request (a file being
    // read, which may replace the trial, keeps it).
    const say = (text, state = 'busy', fillMs) => {
      if (!this.isCurrent(request) && !this.abandoned && this.status.state !== 'busy') request = this.beginStatus(text);
      this.setStatus(request, text, state, fillMs);
    };
    try {
      if (!this.workerHasFile) {
        await this.client.open(this.file.name, this.file.bytes, this.read);
        this.workerHasFile = true;
      }
      const reply = await this.client.fill(
        options,
        ({ done, total, marker }) => {
          this.setProgress(done, Math.max(1, total));
          say(fillProgressText(done, total, marker, performance.now() - started));
        },
        this.context(),
      );
      this.filled = { ...reply, options, coreReport: parseReport(reply) };
      // the gaps accepted are those this fill was asked to write
      this.accepted = (options.accept || []).map((a) => ({ ...a }));
      this.view.filled(this.filled, options);
      this.setProgress(1, 1);
      this.changed();
      say(filledText(reply), 'done', reply.fillMs);
    } catch (e) {
      this.setProgress(0);
      if (e instanceof CancelledError) {
        this.workerHasFile = false; // a fresh worker: it will be sent the file again
        // Stopped for another file: openBytes says so once that file is open.
        if (!this.abandoned) say('Fill cancelled.', 'cancelled');
      } else if (e instanceof EngineStoppedError) {
        this.showError(engineStoppedMessage(e, { fileOpen: !!this.trial }));
        say(e.outOfMemory ? 'Fill failed: out of memory.' : 'Fill failed: the fill engine stopped.', 'error');
      } else {
        this.showError(`Fill failed: ${e.message}`);
        say('Fill failed.', 'error');
      }
    } finally {
      this.busy = false;
      this.cancelling = false;
      this.abandoned = false;
      this.changed();
    }
  }

  // Decisions on the last fill's gaps ([{gap, action, method?, why?}],
  // shared/protocol.js), applied by the core to that fill (session-review.js).
  review(decisions) {
    return applyReview(this, decisions);
  }

  // Stops the running fill (the worker is terminated and replaced).
  cancel() {
    if (!this.busy || this.cancelling) return;
    this.cancelling = true;
    this.changed();
    this.client.cancel();
  }

  // The client replaced a worker that died or whose engine broke.
  engineStopped(error) {
    this.workerHasFile = false;
    this.showError(engineStoppedMessage(error, { fileOpen: !!this.trial }));
    // A fill or an open under way says how it ended itself.
    if (!this.busy && !this.opening) this.noteStatus(this.trial ? 'The fill engine was restarted.' : 'Ready.');
  }
}
