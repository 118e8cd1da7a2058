// The JS face of the wasm module: the bindings return {ok, error, ...}
// values; here a failure becomes a thrown Error with the core's message, and
// the progress callback is wrapped so a JS exception can never unwind
// through wasm frames.
import { readOf } from '../shared/options.js';

export class GaplessError extends Error {
  constructor(message) {
    super(message);
    this.name = 'GaplessError';
  }
}

function check(result) {
  if (!result || typeof result !== 'object') throw new GaplessError('the wasm module returned nothing');
  if (!result.ok) throw new GaplessError(result.error || 'unknown error');
  return result;
}

function asBytes(input) {
  if (typeof input === 'string' || input instanceof Uint8Array) return input;
  if (input instanceof ArrayBuffer) return new Uint8Array(input);
  if (ArrayBuffer.isView(input)) return new Uint8Array(input.buffer, input.byteOffset, input.byteLength);
  throw new TypeError('expected file bytes (Uint8Array, ArrayBuffer) or text');
}

// A JS exception must not unwind through wasm frames: the callback given to
// the module never throws.
function safeCallback(onProgress) {
  if (!onProgress) return null;
  return (done, total, marker) => {
    try {
      onProgress(done, total, marker);
    } catch (e) {
      console.error('gapless progress callback failed', e);
    }
  };
}

// What names the trial in the core's report and summary line: {file (the
// input's name), output (the filled file's name), alternatives (true: keep
// every candidate's fill per gap, for a later review), training (other trials
// whose frames train the fill: [{name, bytes}]), read (how the file and its
// training trials are read: readOf)}. The bindings take it
// as their last argument, always given (embind counts the arguments).
function contextOf(context) {
  const c = context || {};
  const out = {};
  if (typeof c.file === 'string') out.file = c.file;
  if (typeof c.output === 'string') out.output = c.output;
  if (c.alternatives === true) out.alternatives = true;
  // How the file (fill) and its training trials are read: readOf.
  if (c.read) out.read = readOf(c.read);
  // Trials to train on (core fill_trained): [{name, bytes}].
  if (Array.isArray(c.training))
    out.training = c.training.map((t) => ({ name: String(t.name ?? ''), bytes: asBytes(t.bytes) }));
  return out;
}

// `module` is what the Emscripten factory resolves to.
export function createEngine(module) {
  return {
    version: () => module.version(),
    // The core's option defaults, under the keys the page sends: every one
    // of its option table (core/src/options.cpp).
    defaults: () => (typeof module.defaults === 'function' ? module.defaults() : {}),
    // -> {markers, rate, units, format, extension, numFrames, frameNumbers,
    //     times, xyz, gaps, missingFraction, warnings, parseMs}
    parse(bytes, read = {}) {
      return check(module.parse(asBytes(bytes), readOf(read)));
    },
    // -> {xyz, report: {gaps, warnings, pcsUsed, filledCount, unfilledCount},
    //     reportJson (the core's JSON report, the CLI's --report), summaryLine
    //     (the file's line of summary.csv), output (the file's bytes,
    //     Uint8Array), extension, timings}
    fill(bytes, options = {}, onProgress = null, context = {}) {
      return check(module.fillFile(asBytes(bytes), options, safeCallback(onProgress), contextOf(context)));
    },
    // Parse once and keep the trial in wasm: -> parse()'s fields + handle.
    open(bytes, read = {}) {
      return check(module.openTrial(asBytes(bytes), readOf(read)));
    },
    // Fill a copy of an opened trial: -> as fill().
    fillOpened(handle, options = {}, onProgress = null, context = {}) {
      return check(module.fillOpened(handle, options, safeCallback(onProgress), contextOf(context)));
    },
    // The last fill of `handle` (run with context.alternatives) with the
    // user's decisions applied: [{gap (index), action: 'keep' | 'accept' |
    // 'reject' | 'no-data' | 'choose', method?, why?}] -> as fill(), without
    // timings.
    review(handle, decisions, context = {}) {
      return check(module.review(handle, decisions, contextOf(context)));
    },
    // summary.csv: its header, and the line of a file that was not filled
    // ({file, status: 'failed' | 'cancelled', error}); a filled file's line
    // is its fill's summaryLine. Both end with a newline.
    summaryHeader: () => module.summaryHeader(),
    summaryLine: (row) => module.summaryLine(row || {}),
    close(handle) {
      return module.closeTrial(handle);
    },
  };
}

// The written file as text (for the text formats: TRC, CSV, ...).
export function outputText(result) {
  return new TextDecoder().decode(result.output);
}
