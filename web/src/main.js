// The page: wires the worker client, viewer, charts, gap overview and the
// controls together. All parsing and filling happens in the worker.
import './styles.css';
import { GaplessClient, CancelledError, EngineStoppedError } from './protocol.js';
import { createWorker } from './worker-factory.js';
import { Viewer } from './viewer.js';
import { MarkerCharts } from './charts.js';
import { GapOverview, classifyGap, renderErrorLegend } from './gap-overview.js';
import { ErrorPlot } from './error-plot.js';
import { mmPerUnit } from './geometry.js';
import { allSampleKinds, gapIntervals, markerSeries, timeAxis } from './chart-data.js';
import { detectFileType, describeReadError, unsupportedFormatMessage } from './filetype.js';
import { abandonedFillMessage, engineStoppedMessage, fileTooLargeMessage, readerNotesMessage } from './messages.js';
import { buildReport, downloadBlob, filledName, gapRows, installDropTarget, readFileBytes, reportName } from './io.js';
import { METHOD_CHOICES, buildFillOptions, parameterGroups, suggestNeighbours } from './options.js';
import { EXAMPLES } from './examples.js';
import { BatchPanel } from './batch-panel.js';
import { isMarkerFileName, poolSize } from './batch.js';

const $ = (id) => document.getElementById(id);
const MIME = { trc: 'text/plain', csv: 'text/csv', tsv: 'text/tab-separated-values', c3d: 'application/octet-stream' };
const ui = {
  fileInput: $('file-input'),
  example: $('example-button'),
  status: $('status'),
  error: $('error'),
  summary: $('summary'),
  method: $('method-select'),
  fill: $('fill-button'),
  cancel: $('cancel-button'),
  progress: $('progress'),
  download: $('download-button'),
  report: $('report-button'),
  overview: $('gap-overview'),
  canvas: $('viewer'),
  viewerMessage: $('viewer-message'),
  markerLabel: $('marker-label'),
  play: $('play-button'),
  scrubber: $('scrubber'),
  frameLabel: $('frame-label'),
  speed: $('speed'),
  upAxis: $('up-axis'),
  chart: $('chart'),
  table: $('gap-table'),
  held: $('held-gaps'),
  heldPanel: $('held-panel'),
  maxExpected: $('max-expected-error'),
  near: $('p-near'),
  second: $('p-second'),
  suggest: $('suggest-button'),
  dropOverlay: $('drop-overlay'),
};

const state = {
  file: null, // {name, bytes, type}
  trial: null, // parse reply's trial (original xyz, NaN = missing)
  skeleton: null,
  filled: null, // fill reply
  kinds: null,
  t: null,
  selected: -1,
  frame: 0,
  playing: false,
  workerHasFile: false,
  busy: false,
  opening: false, // a file is being read: the fill button stays off
  abandoned: false, // the running fill was stopped because another file was opened
  defaults: {}, // the core's option defaults (the module's defaults())
  accepted: [], // gaps held over the limit that the user accepted: [{marker: name, start}]
};

// A worker that dies or whose engine breaks is replaced by the client; the
// new one has no file until the next fill sends it again.
const client = new GaplessClient(createWorker, {
  onStopped: (error) => {
    state.workerHasFile = false;
    showError(engineStoppedMessage(error, { fileOpen: !!state.trial }));
    // A fill or an open under way says how it ended itself.
    if (!state.busy && !state.opening) noteStatus(state.trial ? 'The fill engine was restarted.' : 'Ready.');
  },
});
let viewer = null;
try {
  viewer = new Viewer(ui.canvas);
} catch (e) {
  ui.viewerMessage.hidden = false;
  ui.viewerMessage.textContent = `3D view unavailable (WebGL could not start: ${e.message}). Filling still works.`;
}
const charts = new MarkerCharts(ui.chart, { onFrame: (f) => setFrame(f) });
const overview = new GapOverview(ui.overview, { onSelect: (m) => selectMarker(m) });
const errorPlot = new ErrorPlot($('error-plot'));

// ---------- status / errors

// Every open, fill and batch is a request with its own number (one counter
// for the page). The status element says which request its text belongs to
// (data-request; 0 is the engine starting) and how far that request got
// (data-state: busy, done, error, cancelled), so whoever waits for "the
// request after the one I saw, finished" is never answered by the text of
// the one before. A request that a later one has replaced can no longer
// write the status.
let lastRequest = 0;
let statusRequest = 0; // the request the status shows
const nextRequest = () => ++lastRequest;

// Starts a request that owns the status, busy with `text`. -> its number.
function beginStatus(text) {
  statusRequest = nextRequest();
  writeStatus(text, 'busy');
  return statusRequest;
}

const isCurrent = (request) => request === statusRequest;

// The status of `request`, if it still owns the status.
function setStatus(request, text, stateName = 'busy', fillMs) {
  if (!isCurrent(request)) return;
  writeStatus(text, stateName, fillMs);
}

// New text for the request shown, which keeps its number and state (the
// engine restarted while nothing ran).
function noteStatus(text) {
  writeStatus(text, ui.status.dataset.state || 'done');
}

function writeStatus(text, stateName, fillMs) {
  ui.status.textContent = text;
  ui.status.dataset.request = String(statusRequest);
  ui.status.dataset.state = stateName;
  if (fillMs === undefined) ui.status.removeAttribute('data-fill-ms');
  else ui.status.dataset.fillMs = String(Math.round(fillMs * 10) / 10);
}

// `notice`: not a failure, but something the user must know (same place,
// calmer colour).
function showError(message, { notice = false } = {}) {
  ui.error.textContent = message;
  ui.error.classList.toggle('notice', notice);
  ui.error.hidden = false;
}

function clearError() {
  ui.error.hidden = true;
  ui.error.textContent = '';
  ui.error.classList.remove('notice');
}

// ---------- method selector

for (const choice of METHOD_CHOICES) {
  const opt = document.createElement('option');
  opt.value = choice.value;
  opt.textContent = choice.label;
  ui.method.appendChild(opt);
}
ui.method.value = 'auto';

function showParameterGroups() {
  const groups = parameterGroups(ui.method.value);
  if (ui.method.value === 'auto') groups.push('none');
  for (const el of document.querySelectorAll('.params')) el.hidden = !groups.includes(el.dataset.group);
  // pca2013 needs its neighbours picked: show them.
  if (groups.includes('pca2013')) $('params-box').open = true;
}
ui.method.addEventListener('change', showParameterGroups);
showParameterGroups();

function selectedNames(select) {
  return Array.from(select.selectedOptions, (o) => o.value);
}

function currentOptions() {
  return buildFillOptions(ui.method.value, {
    sigmaMm: $('p-sigma').value,
    gappedWeight: $('p-gapped-weight').value,
    minCumSv: $('p-min-cum-sv').value,
    basis: $('p-basis').value,
    distalThreshold: $('p-distal').value,
    near: selectedNames(ui.near),
    second: selectedNames(ui.second),
    nearWeight: $('p-near-weight').value,
    secondWeight: $('p-second-weight').value,
    numPcs: $('p-num-pcs').value,
    validate: $('p-validate').checked,
    maxExpectedErrorMm: ui.maxExpected.value,
  });
}

// The ceiling (mm) a fill ran with: its option, else the core's default.
function limitOf(options) {
  const x = options && options.maxExpectedErrorMm;
  return Number.isFinite(x) ? x : state.defaults.maxExpectedErrorMm;
}

function fillNeighbourPickers(markers) {
  for (const select of [ui.near, ui.second]) {
    select.replaceChildren(
      ...markers.map((name) => {
        const o = document.createElement('option');
        o.value = name;
        o.textContent = name;
        return o;
      }),
    );
  }
}

ui.suggest.addEventListener('click', () => {
  const t = state.trial;
  if (!t || state.selected < 0) return;
  const { near, second } = suggestNeighbours(t.xyz, t.markers.length, t.numFrames, state.selected);
  for (const o of ui.near.options) o.selected = near.includes(t.markers.indexOf(o.value));
  for (const o of ui.second.options) o.selected = second.includes(t.markers.indexOf(o.value));
});

// ---------- opening a file

async function readFile(file) {
  return readFileBytes(file);
}

let openingRequest = 0; // the request whose file the worker is reading

const couldNotOpen = (name) =>
  state.trial ? `Could not open ${name}; still showing ${state.file.name}.` : `Could not open ${name}.`;

// Refused before reading (the size) or before the worker sees it (a format
// that is never marker data): shows why and keeps the open trial.
function refuseFile(request, name, message) {
  if (!isCurrent(request)) return;
  showError(message);
  setStatus(request, couldNotOpen(name), 'error');
}

// A File from the picker or a drop: its size is checked before its bytes
// are read into memory. The request starts at once, before the read.
async function openPicked(file) {
  const request = beginStatus(`Reading ${file.name}…`);
  clearError();
  const tooLarge = fileTooLargeMessage(file.name, file.size);
  if (tooLarge) return refuseFile(request, file.name, tooLarge);
  let bytes;
  try {
    bytes = await readFile(file);
  } catch (e) {
    const why = String((e && e.message) || e).replace(/[.\s]+$/, '');
    return refuseFile(request, file.name, `Cannot read "${file.name}": the browser could not read it (${why}).`);
  }
  // Another file was picked while this one was read: that one counts.
  if (!isCurrent(request)) return;
  return openFile(file.name, bytes, request);
}

async function openFile(name, bytes, request = beginStatus(`Reading ${name}…`)) {
  if (!isCurrent(request)) return;
  clearError();
  stop();
  const tooLarge = fileTooLargeMessage(name, bytes.length);
  if (tooLarge) return refuseFile(request, name, tooLarge);
  const type = detectFileType(bytes, name);
  const unsupported = unsupportedFormatMessage(name, type);
  if (unsupported) return refuseFile(request, name, unsupported);
  // A fill still running belongs to the old file: stop it first.
  const abandoned = state.busy ? state.file.name : null;
  if (abandoned) {
    state.abandoned = true;
    client.cancel();
  }
  setStatus(request, `Reading ${name}…`);
  state.opening = true;
  openingRequest = request;
  ui.fill.disabled = true;
  try {
    const reply = await client.open(name, bytes);
    // A later request (another file) replaced this one: the worker's file
    // is not the page's any more, and nothing of this one is shown.
    if (!isCurrent(request)) {
      state.workerHasFile = false;
      return;
    }
    state.file = { name, bytes, type };
    state.workerHasFile = true;
    const opened = showTrial(reply);
    const notes = [abandoned && abandonedFillMessage(abandoned, name), readerNotesMessage(name, reply.trial.warnings)];
    if (notes.some(Boolean)) showError(notes.filter(Boolean).join(' '), { notice: true });
    setStatus(request, opened, 'done');
  } catch (e) {
    if (e instanceof CancelledError) return;
    state.workerHasFile = false;
    if (!isCurrent(request)) return;
    const message =
      e instanceof EngineStoppedError
        ? engineStoppedMessage(e, { fileOpen: !!state.trial })
        : describeReadError(name, type, e.message);
    const first = abandoned ? `${abandonedFillMessage(abandoned, name)} ` : '';
    showError(first + message);
    setStatus(request, couldNotOpen(name), 'error');
    ui.fill.disabled = !state.trial;
  } finally {
    // (a later file being opened keeps the fill button off)
    if (openingRequest === request) state.opening = false;
  }
}

// Shows an opened trial. -> the status text that says so.
function showTrial(reply) {
  const trial = reply.trial;
  state.trial = trial;
  state.skeleton = reply.skeleton;
  state.filled = null;
  state.accepted = [];
  state.frame = 0;
  state.t = timeAxis(trial.numFrames, trial.rate, trial.times);
  state.kinds = allSampleKinds(trial.xyz, null, trial.markers.length, trial.numFrames);
  renderSummary();
  fillNeighbourPickers(trial.markers);
  overview.setTrial(trial.markers, trial.numFrames, trial.gaps);
  renderValidation(null);
  renderGapTable(null);
  renderHeld(null);
  ui.upAxis.value = reply.upAxis;
  if (viewer) {
    viewer.setTrial({
      markers: trial.markers,
      xyz: trial.xyz,
      kinds: state.kinds,
      numFrames: trial.numFrames,
      edges: reply.skeleton.edges,
      units: trial.units,
      upAxis: reply.upAxis,
    });
  }
  ui.scrubber.max = String(Math.max(0, trial.numFrames - 1));
  ui.scrubber.disabled = ui.play.disabled = trial.numFrames < 2;
  ui.fill.disabled = false;
  ui.download.disabled = ui.report.disabled = true;
  ui.progress.value = 0;
  // Select the marker with the most missing frames that still has some
  // data (a never-seen marker has nothing to show).
  let best = 0;
  let bestMissing = -1;
  const missing = new Map();
  for (const g of trial.gaps) missing.set(g.marker, (missing.get(g.marker) || 0) + g.length);
  for (const [m, n] of missing) if (n < trial.numFrames && n > bestMissing) ((best = m), (bestMissing = n));
  selectMarker(trial.markers.length ? best : -1);
  setFrame(0);
  const gapCount = trial.gaps.length;
  const gapped = missing.size;
  if (trial.warnings.length) console.info('reader notes:', trial.warnings);
  return gapCount
    ? `Opened ${state.file.name}: ${gapCount} gap${gapCount === 1 ? '' : 's'} in ${gapped} marker${gapped === 1 ? '' : 's'}. Choose a method and fill.`
    : `Opened ${state.file.name}: no gaps.`;
}

function renderSummary() {
  const t = state.trial;
  const duration = t.rate > 0 ? `${(t.numFrames / t.rate).toFixed(2)} s` : 'unknown (no rate)';
  const rows = [
    ['File', state.file.name],
    ['Format', t.format.toUpperCase()],
    ['Markers', String(t.markers.length)],
    ['Frames', String(t.numFrames)],
    ['Rate', t.rate > 0 ? `${t.rate} Hz` : 'not given'],
    ['Duration', duration],
    ['Units', t.units || '—'],
    ['Missing', `${(100 * t.missingFraction).toFixed(2)} %`],
    ['Gaps', String(t.gaps.length)],
    ['Segments', `${state.skeleton.edges.length} (${state.skeleton.source})`],
  ];
  ui.summary.replaceChildren(
    ...rows.flatMap(([k, v]) => {
      const dt = document.createElement('dt');
      dt.textContent = k;
      const dd = document.createElement('dd');
      dd.textContent = v;
      if (k === 'File' || k === 'Segments') {
        dd.title = v;
        dd.className = 'wide';
      }
      return [dt, dd];
    }),
  );
}

// ---------- selection, frames, playback

function selectMarker(marker) {
  state.selected = marker;
  overview.setSelected(marker);
  viewer?.setSelected(marker);
  ui.markerLabel.textContent = marker >= 0 ? `selected: ${state.trial.markers[marker]}` : '';
  renderCharts();
}

// A long trial's charts are built in a task of their own (after the
// viewer's and the overview's), so opening it does not hold the page's
// thread for all of it at once.
const LONG_TRIAL_FRAMES = 20000;
let chartsPending = 0;
function renderCharts() {
  const t = state.trial;
  if (t && t.numFrames > LONG_TRIAL_FRAMES) {
    if (!chartsPending) chartsPending = setTimeout(renderChartsNow, 0);
    return;
  }
  renderChartsNow();
}

function renderChartsNow() {
  clearTimeout(chartsPending);
  chartsPending = 0;
  const t = state.trial;
  if (!t || state.selected < 0) {
    charts.clear();
    return;
  }
  const { data } = markerSeries(t.xyz, state.filled?.xyz, t.markers.length, t.numFrames, state.selected, state.t, {
    typed: t.numFrames > LONG_TRIAL_FRAMES,
  });
  charts.setData({
    data,
    intervals: gapIntervals(t.gaps, state.selected, state.t),
    label: t.markers[state.selected],
    units: t.units,
  });
  charts.setFrame(state.frame);
}

function setFrame(frame) {
  const t = state.trial;
  if (!t) return;
  state.frame = Math.max(0, Math.min(t.numFrames - 1, Math.round(frame)));
  viewer?.setFrame(state.frame);
  charts.setFrame(state.frame);
  ui.scrubber.value = String(state.frame);
  const time = state.t[state.frame];
  ui.frameLabel.textContent = `frame ${t.frameNumbers[state.frame] ?? state.frame + 1} · ${time.toFixed(3)} s`;
}

let playStart = 0;
let playFrom = 0;
function tick(now) {
  if (!state.playing) return;
  const t = state.trial;
  const rate = t.rate > 0 ? t.rate : 100;
  const speed = parseFloat(ui.speed.value) || 1;
  const advanced = ((now - playStart) / 1000) * rate * speed;
  setFrame((playFrom + Math.floor(advanced)) % t.numFrames);
  requestAnimationFrame(tick);
}

function play() {
  if (!state.trial || state.trial.numFrames < 2) return;
  state.playing = true;
  ui.play.textContent = '❚❚';
  ui.play.setAttribute('aria-label', 'Pause (space)');
  playStart = performance.now();
  playFrom = state.frame;
  requestAnimationFrame(tick);
}

function stop() {
  state.playing = false;
  ui.play.textContent = '▶';
  ui.play.setAttribute('aria-label', 'Play (space)');
}

const togglePlay = () => (state.playing ? stop() : play());
ui.play.addEventListener('click', togglePlay);
ui.speed.addEventListener('change', () => {
  if (state.playing) play();
});
ui.scrubber.addEventListener('input', () => {
  if (state.playing) stop();
  setFrame(parseInt(ui.scrubber.value, 10));
});
ui.upAxis.addEventListener('change', () => viewer?.setUpAxis(ui.upAxis.value));

document.addEventListener('keydown', (e) => {
  if (!state.trial || e.altKey || e.ctrlKey || e.metaKey) return;
  const el = e.target;
  const tag = el && el.tagName;
  const typing = tag === 'INPUT' && el.type !== 'range' && el.type !== 'file' && el.type !== 'button';
  if (typing || tag === 'SELECT' || tag === 'TEXTAREA') return;
  if (e.key === ' ') {
    e.preventDefault();
    togglePlay();
  } else if (e.key === 'ArrowRight' || e.key === 'ArrowLeft') {
    if (el === ui.scrubber) return; // the range input steps itself
    e.preventDefault();
    stop();
    const step = (e.shiftKey ? 10 : 1) * (e.key === 'ArrowRight' ? 1 : -1);
    setFrame(state.frame + step);
  } else if (e.key === 'Home' && el !== ui.scrubber) {
    setFrame(0);
  } else if (e.key === 'End' && el !== ui.scrubber) {
    setFrame(state.trial.numFrames - 1);
  }
});

// ---------- fill / cancel

// `options`: those of the form unless given (an Accept re-runs the last
// fill's options with its accept list).
async function fill(options = currentOptions()) {
  if (!state.trial || state.busy) return;
  clearError();
  state.busy = true;
  ui.fill.disabled = true;
  ui.cancel.disabled = false;
  ui.progress.value = 0;
  ui.progress.removeAttribute('value'); // indeterminate until the first marker
  let request = beginStatus('Filling…');
  // A file refused while this fill runs takes the status for its error; the
  // fill's next message takes it back, as a new request (a file being read,
  // which may replace the trial, keeps it).
  const say = (text, stateName = 'busy', fillMs) => {
    if (!isCurrent(request) && !state.abandoned && ui.status.dataset.state !== 'busy') request = beginStatus(text);
    setStatus(request, text, stateName, fillMs);
  };
  try {
    if (!state.workerHasFile) {
      await client.open(state.file.name, state.file.bytes);
      state.workerHasFile = true;
    }
    const reply = await client.fill(options, ({ done, total, marker }) => {
      ui.progress.max = Math.max(1, total);
      ui.progress.value = done;
      say(`Filling… ${done}/${total} markers (${marker})`);
    });
    say(showFilled(reply, options), 'done', reply.fillMs);
  } catch (e) {
    if (e instanceof CancelledError) {
      state.workerHasFile = false; // a fresh worker: it will be sent the file again
      ui.progress.value = 0;
      // Stopped for another file: openFile says so once that file is open.
      if (!state.abandoned) say('Fill cancelled.', 'cancelled');
    } else if (e instanceof EngineStoppedError) {
      ui.progress.value = 0;
      showError(engineStoppedMessage(e, { fileOpen: !!state.trial }));
      say(e.outOfMemory ? 'Fill failed: out of memory.' : 'Fill failed: the fill engine stopped.', 'error');
    } else {
      ui.progress.value = 0;
      showError(`Fill failed: ${e.message}`);
      say('Fill failed.', 'error');
    }
  } finally {
    state.busy = false;
    state.abandoned = false;
    ui.fill.disabled = !state.trial || state.opening;
    ui.cancel.disabled = true;
    for (const b of ui.held.querySelectorAll('[data-testid=accept-gap]')) b.disabled = false;
  }
}

// Shows a fill's result. -> the status text that says so.
function showFilled(reply, options) {
  const t = state.trial;
  state.filled = { ...reply, options };
  // the gaps accepted are those this fill was asked to write
  state.accepted = (options.accept || []).map((a) => ({ ...a }));
  state.kinds = allSampleKinds(t.xyz, reply.xyz, t.markers.length, t.numFrames);
  viewer?.updateData(reply.xyz, state.kinds);
  renderValidation(reply.report, options);
  renderGapTable(reply.report, options);
  renderHeld(reply.report, options);
  renderCharts();
  ui.progress.max = 1;
  ui.progress.value = 1;
  ui.download.disabled = ui.report.disabled = false;
  const { filledCount, unfilledCount } = reply.report;
  const total = filledCount + unfilledCount;
  const took = `Fill took ${Math.round(reply.fillMs)} ms: `;
  return total === 0
    ? 'No gaps: nothing filled'
    : unfilledCount
      ? `${took}${unfilledCount} of ${total} gaps not filled, ${filledCount} filled`
      : `${took}${filledCount} of ${total} gaps filled`;
}

// Gap colours by expected error, their legend, and the expected error
// against gap length, which exists only when the fill self-validated.
function renderValidation(report, options) {
  const panel = $('error-plot-panel');
  if (!report) {
    renderErrorLegend($('gap-legend'), null);
    errorPlot.clear();
    panel.hidden = true;
    return;
  }
  const scale = mmPerUnit(state.trial.units);
  const counts = overview.setStatus(report.gaps, {
    mmPerUnit: scale,
    reportWarnings: report.warnings,
    limitMm: limitOf(options),
  });
  renderErrorLegend($('gap-legend'), counts);
  const validated = options.method === 'auto' || !!options.validate;
  panel.hidden = !validated;
  if (validated) {
    if (!errorPlot.show(report.gaps, scale)) panel.hidden = true;
  } else errorPlot.clear();
}

// One warning, as shown beside its gap (table, held list).
function warningItem(text) {
  const item = document.createElement('span');
  item.className = 'gap-warning';
  item.setAttribute('data-testid', 'gap-warning');
  item.title = text;
  item.textContent = `⚠ ${text}`;
  return item;
}

function warningsCell(warnings) {
  const td = document.createElement('td');
  td.className = 'warnings';
  td.append(...warnings.map(warningItem));
  return td;
}

// The gap table: a row per gap, coloured as its overview mark (classifyGap),
// its expected error in mm, its warnings beside it.
function renderGapTable(report, options) {
  const tbody = ui.table.tBodies[0];
  if (!report) {
    tbody.replaceChildren();
    ui.table.dataset.rows = '0';
    return;
  }
  const rows = gapRows(state.trial, report);
  const scale = mmPerUnit(state.trial.units);
  const limitMm = limitOf(options);
  tbody.replaceChildren(
    ...rows.map((r, i) => {
      const g = report.gaps[i];
      const c = classifyGap(g, scale, { reportWarnings: report.warnings, markerName: r.marker, limitMm });
      const tr = document.createElement('tr');
      tr.className = `${r.filled ? 'ok' : 'bad'} err-${c.key}`;
      tr.tabIndex = 0;
      tr.dataset.marker = String(r.markerIndex);
      tr.dataset.start = String(g.start);
      tr.dataset.error = c.key;
      tr.dataset.warnings = String(r.warnings.length);
      tr.title = c.text;
      const err = r.expectedMeanMm == null ? '—' : `${r.expectedMeanMm.toFixed(2)} mm`;
      // (a held gap's status is the core's reason, "not filled: best candidate
      // X expects Y mm > limit Z mm"; the row's class says held)
      const cells = [r.marker, r.firstFrame, r.lastFrame, r.frames, r.seconds ?? '—', r.method, r.status, err];
      cells.forEach((v, k) => {
        const td = document.createElement('td');
        td.textContent = String(v);
        if (k === 6) td.className = 'status';
        tr.appendChild(td);
      });
      tr.appendChild(warningsCell(r.warnings));
      return tr;
    }),
  );
  ui.table.dataset.rows = String(rows.length);
}

const isAccepted = (name, start) => state.accepted.some((a) => a.marker === name && a.start === start);
// A gap auto wrote because the user accepted it over the limit (the core
// says so in a warning).
const acceptedOverLimit = (g) => !!g.filled && (g.gapWarnings || []).some((w) => /^accepted over the limit/.test(w));

// Gaps auto held back over the limit, and those accepted since: a row each
// with the held method, its expectation and the limit; Accept re-runs the
// fill with that gap accepted.
function renderHeld(report, options) {
  const tbody = ui.held.tBodies[0];
  const rows = report ? gapRows(state.trial, report) : [];
  const limitMm = limitOf(options);
  const shown = rows
    .map((r, i) => ({ r, g: report.gaps[i] }))
    .filter(({ r, g }) => (r.overLimit && !r.filled) || (acceptedOverLimit(g) && isAccepted(r.marker, g.start)));
  tbody.replaceChildren(
    ...shown.map(({ r, g }) => {
      const accepted = r.filled;
      const tr = document.createElement('tr');
      tr.dataset.marker = String(r.markerIndex);
      tr.dataset.start = String(g.start);
      tr.dataset.state = accepted ? 'accepted' : 'held';
      const mm = accepted ? r.expectedMeanMm : r.heldExpectedMm;
      const cells = [
        r.marker,
        `${r.firstFrame}–${r.lastFrame}`,
        (accepted ? r.method : r.heldMethod) || '—',
        mm == null ? '—' : `${mm.toFixed(2)} mm`,
        Number.isFinite(limitMm) ? `${limitMm} mm` : '—',
      ];
      for (const v of cells) {
        const td = document.createElement('td');
        td.textContent = String(v);
        tr.appendChild(td);
      }
      const td = document.createElement('td');
      td.className = 'status';
      if (accepted) {
        td.append('accepted ');
      } else {
        const button = document.createElement('button');
        button.type = 'button';
        button.textContent = 'Accept';
        button.setAttribute('data-testid', 'accept-gap');
        button.title = `Fill this gap with ${r.heldMethod} anyway (re-runs the fill)`;
        button.disabled = state.busy;
        button.addEventListener('click', () => acceptGap(r.marker, g.start));
        td.append(button);
      }
      td.append(...r.warnings.map(warningItem));
      tr.appendChild(td);
      return tr;
    }),
  );
  ui.held.dataset.rows = String(shown.length);
  ui.heldPanel.hidden = shown.length === 0;
}

// Accepts a held gap: the last fill again, with the same options and every
// gap accepted so far.
function acceptGap(name, start) {
  if (!state.filled || state.busy) return;
  const accept = state.accepted.map((a) => ({ ...a }));
  if (!isAccepted(name, start)) accept.push({ marker: name, start });
  for (const b of ui.held.querySelectorAll('[data-testid=accept-gap]')) b.disabled = true;
  return fill({ ...state.filled.options, accept });
}

ui.table.addEventListener('click', (e) => {
  const tr = e.target.closest('tr[data-marker]');
  if (!tr) return;
  selectMarker(Number(tr.dataset.marker));
  setFrame(Number(tr.dataset.start));
});

ui.fill.addEventListener('click', () =>
  fill(
    state.accepted.length ? { ...currentOptions(), accept: state.accepted.map((a) => ({ ...a })) } : currentOptions(),
  ),
);
ui.cancel.addEventListener('click', () => {
  ui.cancel.disabled = true;
  client.cancel();
});

// ---------- downloads

ui.download.addEventListener('click', () => {
  if (!state.filled) return;
  const name = filledName(state.file.name, state.filled.extension);
  const type = MIME[state.filled.extension] || 'application/octet-stream';
  downloadBlob(state.filled.outputBytes, name, type);
});

ui.report.addEventListener('click', () => {
  if (!state.filled) return;
  const report = buildReport({
    fileName: state.file.name,
    outputName: filledName(state.file.name, state.filled.extension),
    trial: state.trial,
    result: state.filled,
    options: state.filled.options,
    fillMs: state.filled.fillMs,
  });
  downloadBlob(JSON.stringify(report, null, 2), reportName(state.file.name), 'application/json');
});

// ---------- file input, drop, example

// ---------- batch: several files (or a folder) at once, in a pool of workers

const batch = new BatchPanel(
  {
    panel: $('batch-panel'),
    table: $('batch-table'),
    status: $('batch-status'),
    download: $('batch-download'),
    cancel: $('batch-cancel'),
    close: $('batch-close'),
  },
  {
    createClient: () => new GaplessClient(createWorker),
    workers: poolSize(navigator.hardwareConcurrency),
    getOptions: currentOptions,
    checkFile: fileTooLargeMessage,
    onOpen: (entry) => openFile(entry.name, entry.bytes),
    nextRequest,
  },
);

ui.fileInput.addEventListener('change', async () => {
  const files = Array.from(ui.fileInput.files);
  if (!files.length) return;
  ui.fileInput.value = '';
  if (files.length > 1) await batch.start(files.map((file) => ({ file, path: file.name })));
  else await openPicked(files[0]);
});

installDropTarget(
  document,
  (file) => openPicked(file),
  (on) => (ui.dropOverlay.hidden = !on),
  { onFiles: (files) => batch.start(files), keep: isMarkerFileName },
);

if (EXAMPLES.length) {
  const example = EXAMPLES[0];
  ui.example.hidden = false;
  ui.example.title = example.description;
  ui.example.addEventListener('click', async () => {
    const request = beginStatus(`Loading the example (${example.name})…`);
    clearError();
    let bytes;
    try {
      const res = await fetch(example.url);
      if (!res.ok) throw new Error(`HTTP ${res.status}`);
      bytes = new Uint8Array(await res.arrayBuffer());
    } catch (e) {
      if (!isCurrent(request)) return;
      showError(`Could not load the example: ${e.message}`);
      setStatus(request, 'Example unavailable.', 'error');
      return;
    }
    await openFile(example.name, bytes, request);
  });
}

window.addEventListener('resize', () => {
  charts.resize();
  errorPlot.resize();
});

// The core's defaults for the fields that show them (never a literal here).
function showDefaults(reply) {
  state.defaults = (reply && reply.defaults) || {};
  const limit = state.defaults.maxExpectedErrorMm;
  if (ui.maxExpected.value === '' && Number.isFinite(limit)) ui.maxExpected.value = String(limit);
  if (Number.isFinite(limit)) ui.maxExpected.placeholder = String(limit);
}

client.ready.then(
  (reply) => {
    showDefaults(reply);
    setStatus(0, 'Ready. Open a trial (TRC, C3D, CSV or TSV) to begin.', 'done');
  },
  (e) => {
    if (e instanceof CancelledError) return;
    showError(`The fill engine could not start: ${e.message}`);
    setStatus(0, 'The fill engine could not start.', 'error');
  },
);

// Offline after one visit (dist/ over http(s) only; not the file:// page).
if (import.meta.env.MODE !== 'single' && 'serviceWorker' in navigator && /^https?:$/.test(location.protocol)) {
  navigator.serviceWorker.register('./sw.js').catch((e) => console.warn('service worker not registered', e));
}

// For automation and debugging (read-only view of the state).
window.gapless = {
  state,
  get viewer() {
    return viewer;
  },
  get client() {
    return client;
  },
  charts,
  batch,
};
