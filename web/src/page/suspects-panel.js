// The fill's suspect frames: runs of frames where a measured marker lies
// far from where the other markers put it (a swap, a ghost, a marker
// knocked loose), as the core finds them (report `suspects`; the JSON
// report's `suspect_frames`, docs/formats.md). Listed for the user to
// check, never changed by a fill. Clicking a row (or Enter on it) shows
// that marker at the run's first frame in the viewer and the charts.
//
// Hooks: the panel is data-testid="suspects" (data-count); each row
// data-testid="suspect-row" with data-marker (the marker's index),
// data-marker-name, data-start and data-end (0-based, inclusive),
// data-first and data-last (the file's own frame numbers), data-max-mm and
// data-typical-mm (the core's distances from the reconstruction, in mm),
// and aria-selected (the row last jumped to).
import { fileFrame, formatMm } from '../shared/gaps.js';

// One row per suspect run: the report's suspects with the JSON report's
// frame numbers (`core`: its suspect_frames, when it matches).
export function suspectRows(trial, suspects, core = []) {
  return (suspects || []).map((q, i) => {
    const c = core[i] && core[i].start === q.start && core[i].end === q.end ? core[i] : null;
    return {
      marker: q.marker,
      name: trial.markers[q.marker],
      start: q.start,
      end: q.end,
      first: c ? c.first_frame : fileFrame(trial.frameNumbers, trial.numFrames, q.start),
      last: c ? c.last_frame : fileFrame(trial.frameNumbers, trial.numFrames, q.end),
      frames: q.end - q.start + 1,
      maxMm: q.maxMm,
      typicalMm: q.typicalMm,
    };
  });
}

// [label, cell text, header tooltip]
const COLUMNS = [
  ['Marker', (r) => r.name],
  ['First frame', (r) => r.first],
  ['Last frame', (r) => r.last],
  ['Frames', (r) => r.frames],
  [
    'Largest distance',
    (r) => formatMm(r.maxMm),
    "The measured marker's largest distance from its reconstruction by the other markers",
  ],
  [
    'Typical distance',
    (r) => formatMm(r.typicalMm),
    "The marker's median distance from its reconstruction over the trial",
  ],
];

export class SuspectsPanel {
  // el: {panel, table, note}; jump(marker, frame): show that marker at that
  // frame.
  constructor(el, { jump }) {
    this.el = el;
    this.jump = jump;
    this.rows = [];
    const head = document.createElement('tr');
    for (const [label, , title] of COLUMNS) {
      const th = document.createElement('th');
      th.textContent = label;
      if (title) th.title = title;
      head.appendChild(th);
    }
    (el.table.tHead || el.table.createTHead()).replaceChildren(head);
    const pick = (tr) => tr && this.pick(Number(tr.dataset.row));
    el.table.addEventListener('click', (e) => pick(e.target.closest('tr[data-row]')));
    el.table.addEventListener('keydown', (e) => e.key === 'Enter' && pick(e.target.closest('tr[data-row]')));
  }

  // A fill's (or review's) reply, or null before any fill.
  show(trial, filled) {
    const { panel, table, note } = this.el;
    if (!filled) {
      this.rows = [];
      panel.hidden = true;
      table.tBodies[0].replaceChildren();
      panel.dataset.count = '0';
      return;
    }
    const core = (filled.coreReport && filled.coreReport.suspect_frames) || [];
    this.rows = suspectRows(trial, filled.report.suspects, core);
    panel.hidden = false;
    panel.dataset.count = String(this.rows.length);
    table.hidden = this.rows.length === 0;
    note.textContent = this.rows.length
      ? `${this.rows.length} run${this.rows.length === 1 ? '' : 's'} of frames where a measured marker lies far from ` +
        'where the other markers put it (a swap, a ghost, a marker knocked loose). Check them: the fill never ' +
        'changes measured samples, so these frames stay as recorded.'
      : 'No suspect frames: every measured marker lies where the other markers put it. (The fill never changes ' +
        'measured samples.)';
    table.tBodies[0].replaceChildren(
      ...this.rows.map((r, i) => {
        const tr = document.createElement('tr');
        tr.tabIndex = 0;
        tr.setAttribute('data-testid', 'suspect-row');
        tr.setAttribute('aria-selected', 'false');
        Object.assign(tr.dataset, {
          row: String(i),
          marker: String(r.marker),
          markerName: r.name,
          start: String(r.start),
          end: String(r.end),
          first: String(r.first),
          last: String(r.last),
          maxMm: String(r.maxMm),
          typicalMm: String(r.typicalMm),
        });
        tr.title = `${r.name}, frames ${r.first}–${r.last}: up to ${formatMm(r.maxMm)} from where the other markers put it (typically ${formatMm(r.typicalMm)}); not changed by the fill`;
        for (const [, text] of COLUMNS) {
          const td = document.createElement('td');
          td.textContent = String(text(r));
          tr.appendChild(td);
        }
        return tr;
      }),
    );
  }

  pick(i) {
    const r = this.rows[i];
    if (!r) return;
    for (const tr of this.el.table.tBodies[0].rows)
      tr.setAttribute('aria-selected', Number(tr.dataset.row) === i ? 'true' : 'false');
    this.jump(r.marker, r.start);
  }
}
