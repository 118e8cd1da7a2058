// The page: wires the session (open, fill, cancel: session.js), the Fill
// form, the trial's views, playback, the gap tables, the review, the
// suspect frames, the downloads and the batch panel to the DOM and to each
// other. All parsing and filling happens in the worker.
import './styles/base.css';
import './styles/form.css';
import './styles/stage.css';
import './styles/gaps.css';
import './styles/batch.css';
import { GaplessClient } from './worker-client.js';
import { createWorker } from './worker-factory.js';
import { Session } from './session.js';
import { MethodPanel } from './method-panel.js';
import { TrialView } from './trial-view.js';
import { Playback } from './playback.js';
import { GapTables } from './gap-table.js';
import { ReviewPanel } from './review-panel.js';
import { SuspectsPanel } from './suspects-panel.js';
import { BatchPanel } from './batch-panel.js';
import { poolSize } from './batch.js';
import { renderError, renderProgress, renderStatus } from './status.js';
import { downloadFilled, downloadReport } from './downloads.js';
import { installDropTarget, readFileBytes } from './files.js';
import { EXAMPLES } from './examples.js';
import { isMarkerFileName } from '../shared/filetype.js';
import { fileTooLargeMessage } from '../shared/messages.js';
import { hasZeroTriplets } from '../shared/options.js';

const $ = (id) => document.getElementById(id);
const ui = {
  fileInput: $('file-input'),
  example: $('example-button'),
  status: $('status'),
  error: $('error'),
  fill: $('fill-button'),
  cancel: $('cancel-button'),
  progress: $('progress'),
  download: $('download-button'),
  report: $('report-button'),
  dropOverlay: $('drop-overlay'),
  zerosLabel: $('zeros-missing-label'),
  zeros: $('zeros-missing'),
};

// "0, 0, 0 is a gap": offered for a TRC that has such samples, and kept in
// view while it is ticked.
function showReadOptions(trial) {
  ui.zeros.checked = session.read.zerosMissing;
  ui.zerosLabel.hidden = !(session.read.zerosMissing || hasZeroTriplets(trial));
}

// The session starts the worker at once; the views it draws into are made
// below, before anything can reach them (the worker's first reply).
const session = new Session({
  createClient: ({ onStopped }) => new GaplessClient(createWorker, { onStopped }),
  readFile: readFileBytes,
  view: {
    status: (status) => renderStatus(ui.status, status),
    error: (error) => renderError(ui.error, error),
    progress: (progress) => renderProgress(ui.progress, progress),
    controls: (can) => {
      ui.fill.disabled = !can.fill;
      ui.cancel.disabled = !can.cancel;
      // (not while a fill or a review is applied: the download follows it)
      ui.download.disabled = ui.report.disabled = !can.download || session.busy;
      tables.setAcceptEnabled(can.accept);
    },
    ready: (defaults) => form.showDefaults(defaults),
    opening: () => playback.stop(),
    opened: (reply) => {
      showReadOptions(reply.trial);
      trialView.showTrial(session.file.name, reply);
      form.setMarkers(reply.trial.markers);
      review.show(null, null);
      suspects.show(null, null);
      playback.setTrial(reply.trial, trialView.t);
      trialView.selectMarker(trialView.firstMarker());
      playback.setFrame(0);
    },
    filled: (filled, options) => {
      const limitMm = session.limitOf(options);
      trialView.showFilled(filled, { limitMm, validated: session.validated(options) });
      review.show(session.trial, filled, { limitMm, isAccepted: (name, start) => session.isAccepted(name, start) });
      suspects.show(session.trial, filled);
    },
  },
});

const trialView = new TrialView(
  {
    summary: $('summary'),
    notes: $('trial-notes'),
    canvas: $('viewer'),
    viewerMessage: $('viewer-message'),
    markerLabel: $('marker-label'),
    upAxis: $('up-axis'),
    follow: $('follow-pelvis'),
    resetView: $('reset-view'),
    split: $('stage-split'),
    chart: $('chart'),
    overview: $('gap-overview'),
    legend: $('gap-legend'),
    errorPlot: $('error-plot'),
    errorPlotPanel: $('error-plot-panel'),
    ghostLabels: $('ghost-labels'),
    altLegend: $('alt-legend'),
  },
  { onFrame: (frame) => playback.setFrame(frame) },
);

const playback = new Playback(
  { play: $('play-button'), scrubber: $('scrubber'), frameLabel: $('frame-label'), speed: $('speed') },
  { onFrame: (frame) => trialView.showFrame(frame) },
);
playback.installKeys(document);

const form = new MethodPanel(document, { target: () => ({ trial: session.trial, marker: trialView.selected }) });

const tables = new GapTables(
  { table: $('gap-table'), held: $('held-gaps'), heldPanel: $('held-panel') },
  {
    onSelect: (gap) => review.selectGap(gap),
    onSort: (key) => review.sortBy(key),
    onAccept: (name, start) => session.acceptGap(name, start),
  },
);

// The review of the fill: the gap table's order and filters, decisions on
// the selected gap (sent to the worker, whose reply is downloaded and
// drawn), undo and redo, the keys.
const review = new ReviewPanel(
  {
    bar: $('review-bar'),
    selection: $('review-selection'),
    marker: $('review-marker'),
    method: $('review-method'),
    status: $('review-status'),
    count: $('review-count'),
    accept: $('gap-accept'),
    reject: $('gap-reject'),
    noData: $('gap-no-data'),
    choose: $('gap-choose'),
    undo: $('review-undo'),
    redo: $('review-redo'),
    belowMm: $('accept-below-mm'),
    acceptBelow: $('accept-below'),
    reason: $('gap-reason'),
    deselect: $('gap-deselect'),
    carry: $('review-carry'),
  },
  {
    tables,
    send: (decisions) => session.review(decisions),
    jump: (marker, frame) => jumpTo(marker, frame),
    // the other candidates of the gap selected, in the charts and the viewer
    onSelection: (gap, index) => trialView.showAlternatives(gap, index),
  },
);
review.installKeys(document);

// The marker selected, playback at the frame (a gap's or suspect run's first).
function jumpTo(marker, frame) {
  playback.stop();
  trialView.selectMarker(marker);
  playback.setFrame(frame);
}

// The fill's suspect frames: listed, never changed; a row, the Previous /
// Next buttons and [ / ] jump to a run.
const suspects = new SuspectsPanel(
  {
    panel: $('suspects-panel'),
    table: $('suspects-table'),
    note: $('suspects-note'),
    prev: $('suspect-prev'),
    next: $('suspect-next'),
    position: $('suspect-position'),
  },
  { jump: jumpTo },
);
suspects.installKeys(document);

ui.fill.addEventListener('click', () => session.fillWith(form.options()));
ui.zeros.addEventListener('change', () => session.setZerosMissing(ui.zeros.checked));
ui.cancel.addEventListener('click', () => session.cancel());
ui.download.addEventListener('click', () => session.filled && downloadFilled(session.file, session.filled));
ui.report.addEventListener('click', () => session.filled && downloadReport(session.file, session.filled));

// Several files (or a folder) at once, in a pool of workers.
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
    getOptions: () => form.options(),
    getRead: () => session.read,
    checkFile: fileTooLargeMessage,
    onOpen: (entry) => session.openBytes(entry.name, entry.bytes),
    nextRequest: () => session.nextRequest(),
  },
);

ui.fileInput.addEventListener('change', async () => {
  const files = Array.from(ui.fileInput.files);
  if (!files.length) return;
  ui.fileInput.value = '';
  if (files.length > 1) await batch.start(files.map((file) => ({ file, path: file.name })));
  else await session.openPicked(files[0]);
});

installDropTarget(
  document,
  (file) => session.openPicked(file),
  (on) => (ui.dropOverlay.hidden = !on),
  { onFiles: (files) => batch.start(files), keep: isMarkerFileName },
);

if (EXAMPLES.length) {
  const example = EXAMPLES[0];
  ui.example.hidden = false;
  ui.example.title = example.description;
  ui.example.addEventListener('click', () =>
    session.openExample(example, async (url) => {
      const res = await fetch(url);
      if (!res.ok) throw new Error(`HTTP ${res.status}`);
      return new Uint8Array(await res.arrayBuffer());
    }),
  );
}

window.addEventListener('resize', () => trialView.resize());

session.start();

// Offline after one visit (dist/ over http(s) only; not the file:// page).
if (import.meta.env.MODE !== 'single' && 'serviceWorker' in navigator && /^https?:$/.test(location.protocol)) {
  navigator.serviceWorker.register('./sw.js').catch((e) => console.warn('service worker not registered', e));
}

// For automation and debugging (a read-only view of the state).
window.gapless = {
  state: {
    get file() {
      return session.file;
    },
    get trial() {
      return session.trial;
    },
    get filled() {
      return session.filled;
    },
    get accepted() {
      return session.accepted;
    },
    get defaults() {
      return session.defaults;
    },
    get busy() {
      return session.busy;
    },
    get selected() {
      return trialView.selected;
    },
    get review() {
      return { decisions: review.review.decisions(), selected: review.review.selected, order: review.review.visible() };
    },
    get frame() {
      return playback.frame;
    },
    get playing() {
      return playback.playing;
    },
  },
  session,
  get viewer() {
    return trialView.viewer;
  },
  client: session.client,
  charts: trialView.charts,
  batch,
};
