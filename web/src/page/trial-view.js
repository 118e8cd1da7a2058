// The open trial on the page: its summary, the three.js stick figure, the
// gap overview (and, after a fill, each gap's colour and the legend), the
// charts of the selected marker, and the expected error against gap length.
// For the gap under review, the other candidates' fills: faint lines in the
// charts, ghost markers in the viewer, and their legend (alternatives-view.js).
import { Viewer, ViewSplit } from './viewer.js';
import { MarkerCharts } from './charts.js';
import { GapOverview, renderErrorLegend } from './gap-overview.js';
import { ErrorPlot } from './error-plot.js';
import { mmPerUnit } from '../shared/geometry.js';
import { allSampleKinds, gapIntervals, markerSeries } from '../shared/chart-data.js';
import { frameTimes } from './playback.js';
import { alternativesOf, alternativePaths } from '../shared/alternatives.js';
import { renderAlternativesLegend } from './alternatives-view.js';
import { trialWarnings } from '../shared/gaps.js';
import { pageWording } from '../shared/messages.js';

// The notes about the whole trial: what the reader noted on opening it, and
// what the fill noted about the trial (the report's warnings that name no
// gap), as the CLI prints them. They stay in view after a fill; at most
// NOTES_SHOWN of each, with how many more.
const NOTES_SHOWN = 8;
export function renderTrialNotes(el, readerNotes, fillNotes) {
  if (!el) return;
  const items = [];
  const add = (list, label) => {
    list.slice(0, NOTES_SHOWN).forEach((w) => items.push(`${label}: ${pageWording(String(w))}`));
    if (list.length > NOTES_SHOWN) items.push(`${label}: and ${list.length - NOTES_SHOWN} more (in the report)`);
  };
  add(readerNotes || [], 'Reading');
  add(fillNotes || [], 'Fill');
  el.replaceChildren(
    ...items.map((text) => {
      const li = document.createElement('li');
      li.textContent = text;
      return li;
    }),
  );
  el.dataset.count = String(items.length);
  el.hidden = items.length === 0;
}

// A long trial's charts are built in a task of their own (after the
// viewer's and the overview's), so opening it does not hold the page's
// thread for all of it at once.
const LONG_TRIAL_FRAMES = 20000;
// Frames shown on each side of the gap under review, at least.
const GAP_MARGIN = 25;

export class TrialView {
  // el: {summary, canvas, viewerMessage, markerLabel, upAxis, follow,
  // resetView, split, chart, overview, legend, errorPlot, errorPlotPanel,
  // ghostLabels, altLegend}.
  // onFrame(frame): a click on a chart picks a frame; onSelect(marker):
  // after a marker is selected.
  constructor(el, { onFrame, onSelect = () => {} }) {
    this.el = el;
    this.onSelect = onSelect;
    this.trial = null;
    this.filledXyz = null;
    this.kinds = null;
    this.t = null;
    this.selected = -1;
    this.frame = 0;
    this.chartsPending = 0;
    this.suspects = []; // the fill's suspect frames ({marker, start, end})
    this.altGap = null; // the gap under review (a report gap), and its alternatives
    this.alternatives = [];
    this.altLines = [];
    this.viewer = null;
    try {
      this.viewer = new Viewer(el.canvas, {
        follow: el.follow,
        resetView: el.resetView,
        ghostLabels: el.ghostLabels,
      });
    } catch (e) {
      el.viewerMessage.hidden = false;
      el.viewerMessage.textContent = `3D view unavailable (WebGL could not start: ${e.message}). Filling still works.`;
    }
    this.charts = new MarkerCharts(el.chart, { onFrame });
    if (el.split) this.split = new ViewSplit(el.split, el.canvas.parentElement, el.chart);
    this.overview = new GapOverview(el.overview, { onSelect: (m) => this.selectMarker(m) });
    this.errorPlot = new ErrorPlot(el.errorPlot);
    el.upAxis.addEventListener('change', () => this.viewer?.setUpAxis(el.upAxis.value));
  }

  // An opened trial (the open reply) from the file `name`.
  showTrial(name, { trial, skeleton, upAxis }) {
    this.trial = trial;
    this.filledXyz = null;
    this.suspects = [];
    this.frame = 0;
    this.t = frameTimes(trial);
    this.kinds = allSampleKinds(trial.xyz, null, trial.markers.length, trial.numFrames);
    this.renderSummary(name, skeleton);
    this.readerNotes = trial.warnings || [];
    renderTrialNotes(this.el.notes, this.readerNotes, []);
    this.overview.setTrial(trial.markers, trial.numFrames, trial.gaps, trial.frameNumbers);
    this.showValidation(null);
    this.el.upAxis.value = upAxis;
    this.viewer?.setTrial({
      markers: trial.markers,
      xyz: trial.xyz,
      kinds: this.kinds,
      numFrames: trial.numFrames,
      edges: skeleton.edges,
      units: trial.units,
      upAxis,
    });
  }

  // The marker to show first: the one with the most missing frames that
  // still has some data (a never-seen marker has nothing to show).
  firstMarker() {
    const t = this.trial;
    let best = 0;
    let bestMissing = -1;
    const missing = new Map();
    for (const g of t.gaps) missing.set(g.marker, (missing.get(g.marker) || 0) + g.length);
    for (const [m, n] of missing) if (n < t.numFrames && n > bestMissing) ((best = m), (bestMissing = n));
    return t.markers.length ? best : -1;
  }

  // A fill's result: the filled samples in the viewer and charts, the gaps
  // coloured by expected error. `limitMm`: the ceiling it ran with;
  // `validated`: whether it self-validated (the plot exists only then).
  showFilled(filled, { limitMm, validated }) {
    const t = this.trial;
    this.filledXyz = filled.xyz;
    this.kinds = allSampleKinds(t.xyz, filled.xyz, t.markers.length, t.numFrames);
    this.viewer?.updateData(filled.xyz, this.kinds);
    this.suspects = filled.report.suspects || [];
    renderTrialNotes(this.el.notes, this.readerNotes, trialWarnings(filled.report.warnings, t.markers));
    this.showValidation(filled.report, { limitMm, validated });
    this.renderCharts();
  }

  // The gap under review (a report gap with its alternatives, and its
  // index in the report), or null: its other candidates drawn faintly in
  // the charts and as ghosts in 3D.
  showAlternatives(gap, index = null) {
    if (gap === this.altGap) return;
    const t = this.trial;
    this.altGap = gap && t ? gap : null;
    this.alternatives = this.altGap ? alternativesOf(gap) : [];
    this.altLines = this.alternatives.length
      ? alternativePaths(this.alternatives, gap, t.xyz, t.markers.length, this.t)
      : [];
    this.viewer?.setGhosts(this.altGap, this.alternatives);
    renderAlternativesLegend(this.el.altLegend, this.altGap ? index : null, this.alternatives, this.altGap);
    this.renderCharts();
  }

  // Whether the charts show the gap under review (they show its marker).
  chartsOnGap() {
    return !!this.altGap && this.altGap.marker === this.selected;
  }

  // The frames the charts show: the gap under review and as many frames on
  // each side (at least GAP_MARGIN), so its fill and the alternatives can be
  // told apart; else the whole trial. -> [first, last] (0-based)
  chartWindow() {
    const n = this.trial.numFrames;
    if (!this.chartsOnGap()) return [0, n - 1];
    const { start, end } = this.altGap;
    const pad = Math.max(GAP_MARGIN, end - start + 1);
    return [Math.max(0, start - pad), Math.min(n - 1, end + pad)];
  }

  // Gap colours by expected error, their legend, and the expected error
  // against gap length, which exists only when the fill self-validated.
  showValidation(report, { limitMm, validated } = {}) {
    const { legend, errorPlotPanel: panel } = this.el;
    if (!report) {
      renderErrorLegend(legend, null);
      this.errorPlot.clear();
      panel.hidden = true;
      return;
    }
    const scale = mmPerUnit(this.trial.units);
    const counts = this.overview.setStatus(report.gaps, { mmPerUnit: scale, reportWarnings: report.warnings, limitMm });
    renderErrorLegend(legend, counts);
    panel.hidden = !validated;
    if (validated) {
      if (!this.errorPlot.show(report.gaps, scale)) panel.hidden = true;
    } else this.errorPlot.clear();
  }

  renderSummary(name, skeleton) {
    const t = this.trial;
    const duration = t.rate > 0 ? `${(t.numFrames / t.rate).toFixed(2)} s` : 'unknown (no rate)';
    const rows = [
      ['File', name],
      ['Format', t.format.toUpperCase()],
      ['Markers', String(t.markers.length)],
      ['Frames', String(t.numFrames)],
      ['Rate', t.rate > 0 ? `${t.rate} Hz` : 'not given'],
      ['Duration', duration],
      ['Units', t.units || '—'],
      ['Missing', `${(100 * t.missingFraction).toFixed(2)} %`],
      ['Gaps', String(t.gaps.length)],
      ['Segments', `${skeleton.edges.length} (${skeleton.source})`],
    ];
    this.el.summary.replaceChildren(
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

  selectMarker(marker) {
    this.selected = marker;
    this.overview.setSelected(marker);
    this.viewer?.setSelected(marker);
    this.el.markerLabel.textContent = marker >= 0 ? `selected: ${this.trial.markers[marker]}` : '';
    this.renderCharts();
    this.onSelect(marker);
  }

  renderCharts() {
    const t = this.trial;
    if (t && t.numFrames > LONG_TRIAL_FRAMES) {
      if (!this.chartsPending) this.chartsPending = setTimeout(() => this.renderChartsNow(), 0);
      return;
    }
    this.renderChartsNow();
  }

  renderChartsNow() {
    clearTimeout(this.chartsPending);
    this.chartsPending = 0;
    const t = this.trial;
    if (!t || this.selected < 0) {
      this.charts.clear();
      return;
    }
    const { data } = markerSeries(t.xyz, this.filledXyz, t.markers.length, t.numFrames, this.selected, this.t, {
      typed: t.numFrames > LONG_TRIAL_FRAMES,
    });
    const [lo, hi] = this.chartWindow();
    const whole = lo === 0 && hi === t.numFrames - 1;
    this.charts.setData({
      data: whole ? data : data.map((c) => c.slice(lo, hi + 1)),
      times: this.t,
      window: whole ? null : [lo, hi],
      intervals: gapIntervals(t.gaps, this.selected, this.t),
      suspects: gapIntervals(this.suspects, this.selected, this.t),
      alternatives: this.chartsOnGap() ? this.altLines : [],
      label: t.markers[this.selected],
      units: t.units,
    });
    this.charts.setFrame(this.frame);
  }

  // The frame shown (playback.js moves it).
  showFrame(frame) {
    this.frame = frame;
    this.viewer?.setFrame(frame);
    this.charts.setFrame(frame);
  }

  resize() {
    this.charts.resize();
    this.errorPlot.resize();
  }
}
