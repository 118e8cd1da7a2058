// The review of a fill on the page: the gap table in the review's order
// (review.js), its filters, the buttons for the selected gap (accept,
// reject, no data, another candidate's fill), accept all below X mm, undo
// and redo, and the keys: N / P the next and previous gap listed, A accept,
// R reject, Z undo, Shift+Z or Y redo, Escape: no gap selected (not while
// typing in a field). The reason field's text goes with the next decision
// (the core's `why`, the report's decision_why) and is then cleared.
//
// After each decision the whole list goes to the worker (`send`, the
// session's review): the core applies it to the fill, and its reply (the
// file, the report, the samples) is what is downloaded and drawn. Decisions
// made while one is applied are sent once it is done, the latest list only.
//
// A new fill of the same trial keeps the decisions whose gap is still the
// same (review-carry.js) and has the core apply them again; the carry note
// (data-kept, data-dropped) says how many were kept and which were dropped.
import { fileFrame, formatMm as mm, gapRows } from '../shared/gaps.js';
import { Review, reviewItems } from './review.js';
import { carryDecisions, carryText, decidedGaps } from './review-carry.js';

// What the status filter offers (data-status).
const STATUSES = ['filled', 'not-filled', 'rejected', 'accepted', 'no-data'];

function setOptions(select, values, allLabel, label = (v) => v) {
  const keep = select.value;
  const all = new Option(allLabel, '');
  select.replaceChildren(all, ...values.map((v) => new Option(label(v), v)));
  select.value = values.includes(keep) ? keep : '';
}

// Whether a key press is typing (then the review's keys do nothing).
export function isTyping(el) {
  if (!el) return false;
  const tag = el.tagName;
  if (tag === 'TEXTAREA' || tag === 'SELECT' || el.isContentEditable) return true;
  return tag === 'INPUT' && !['button', 'checkbox', 'radio', 'range', 'file', 'submit', 'reset'].includes(el.type);
}

export class ReviewPanel {
  // el: {bar, selection, marker, method, status (the filters), accept,
  // reject, noData, choose, undo, redo, belowMm, acceptBelow, count,
  // reason, deselect, carry}; tables: the GapTables; send(decisions) -> a
  // promise, once applied; jump(marker, frame): show that marker at that
  // frame; onSelection(gap, index): the report gap selected (null: none),
  // after every change of the selection or of the fill.
  constructor(el, { tables, send, jump, onSelection = () => {} }) {
    this.el = el;
    this.tables = tables;
    this.send = send;
    this.jump = jump;
    this.onSelection = onSelection;
    this.review = new Review();
    this.view = null; // {trial, report, coreReport, limitMm, isAccepted}
    this.base = []; // the fill's gaps, before any decision
    this.sending = false;
    this.dirty = false;
    const on = (node, type, f) => node.addEventListener(type, f);
    on(el.accept, 'click', () => this.decide('accept'));
    on(el.reject, 'click', () => this.decide('reject'));
    on(el.noData, 'click', () => this.decide('no-data'));
    on(el.choose, 'change', () => el.choose.value && this.decide('choose', el.choose.value));
    on(el.undo, 'click', () => this.history('undo'));
    on(el.redo, 'click', () => this.history('redo'));
    on(el.acceptBelow, 'click', () => this.acceptBelow());
    on(el.deselect, 'click', () => this.selectGap(null));
    for (const key of ['marker', 'method', 'status'])
      on(el[key], 'change', () => {
        this.review.setFilter({ [key]: el[key].value });
        this.render();
      });
    setOptions(el.status, STATUSES, 'any status');
  }

  // The table's callbacks (GapTables onSelect, onSort).
  selectGap(index, { focus = false } = {}) {
    const g = this.review.item(this.review.select(index));
    this.showSelection({ focus });
    if (g && this.view) this.jump(this.view.report.gaps[g.index].marker, g.start);
  }

  // The selected gap's report entry to the views (null: none).
  showSelected() {
    const r = this.review;
    const g = this.view && r.item(r.selected);
    if (g) this.onSelection(this.view.report.gaps[g.index], g.index);
    else this.onSelection(null, null);
  }

  sortBy(key) {
    this.review.toggleSort(key);
    this.render();
  }

  // A fill or a review's reply to draw: a fill (no `decisions`) starts a
  // new review.
  show(trial, filled, { limitMm = null, isAccepted = () => false } = {}) {
    if (!filled) {
      this.view = null;
      this.base = [];
      this.review.reset([]);
      this.tables.clear();
      this.el.bar.hidden = true;
      this.showCarry(null);
      this.showSelected();
      return;
    }
    const { report, coreReport } = filled;
    // (the decisions of the last fill of this trial, if this is a new one)
    const previous =
      !filled.decisions && this.view && this.view.trial === trial
        ? decidedGaps(this.review.decisions(), (i) => this.review.item(i))
        : [];
    this.view = { trial, report, coreReport, limitMm, isAccepted };
    this.rows = gapRows(trial, report, coreReport);
    if (!filled.decisions) {
      this.base = report.gaps;
      this.review.reset(reviewItems(this.rows, report.gaps));
      this.carry(trial, previous);
    } else this.review.update(reviewItems(this.rows, report.gaps, this.base));
    this.el.bar.hidden = this.rows.length === 0;
    this.render();
  }

  // A new fill: the previous decisions whose gap is the same, as one undo
  // step, sent to the core once the fill's request has ended (the session
  // takes no review while it is busy: hence the microtask).
  carry(trial, previous) {
    if (!previous.length) return this.showCarry(null);
    const r = this.review;
    const result = carryDecisions(previous, r.items, (i, action, method) => r.can(i, action, method));
    if (result.kept.length && r.decideMany(result.kept)) queueMicrotask(() => this.sync());
    const frame = (f) => fileFrame(trial.frameNumbers, trial.numFrames, f);
    this.showCarry(
      result,
      carryText(result, (p) => `${frame(p.start)}–${frame(p.end)}`),
    );
  }

  showCarry(result, text = '') {
    const { carry } = this.el;
    if (!carry) return;
    carry.hidden = !result;
    carry.textContent = text;
    carry.dataset.kept = String(result ? result.kept.length : 0);
    carry.dataset.dropped = String(result ? result.dropped.length : 0);
  }

  render() {
    const r = this.review;
    if (!this.view) return;
    const choices = r.choices();
    setOptions(this.el.marker, choices.marker, 'every marker');
    setOptions(this.el.method, choices.method, 'every method');
    const order = r.visible();
    const focused = this.tables.el.table.contains(document.activeElement);
    this.tables.show(this.view.trial, this.view.report, { ...this.view, order, rows: this.rows });
    this.tables.setSort(r.sort);
    this.el.count.textContent = `${order.length} of ${r.items.length} gaps listed`;
    this.showSelection({ focus: focused });
  }

  // The selected gap in the table, and the buttons for it.
  showSelection({ focus = false } = {}) {
    const r = this.review;
    const g = r.item(r.selected);
    this.tables.select(g ? g.index : null, { focus });
    const { el } = this;
    const d = g && r.decision(g.index);
    const yours = d
      ? ` (your decision: ${d.action}${d.method ? ` ${d.method}` : ''}${d.why ? `, “${d.why}”` : ''})`
      : '';
    el.selection.textContent = g
      ? `${g.marker}, ${this.rows[g.index].firstFrame}–${this.rows[g.index].lastFrame}: ${g.status}${yours}`
      : 'No gap selected (N: the next one).';
    if (el.deselect) el.deselect.disabled = !g;
    el.accept.disabled = !g || !r.can(g.index, 'accept');
    el.reject.disabled = el.noData.disabled = !g;
    const alternatives = g ? g.alternatives : [];
    el.choose.replaceChildren(
      new Option(alternatives.length ? 'another fill…' : 'no other fill', ''),
      ...alternatives.map((a) => new Option(`${a.method} (${mm(a.expectedMeanMm)})`, a.method)),
    );
    el.choose.value = d && d.action === 'choose' ? d.method : '';
    el.choose.disabled = !alternatives.length;
    el.undo.disabled = !r.canUndo;
    el.redo.disabled = !r.canRedo;
    el.acceptBelow.disabled = !r.items.length;
    this.showSelected();
  }

  // ---------- decisions

  // The reason typed for the next decision ('' for none).
  reason() {
    return this.el.reason ? this.el.reason.value.trim() : '';
  }

  // A decision taken: the reason went with it.
  used() {
    if (this.el.reason) this.el.reason.value = '';
    this.changed();
  }

  decide(action, method) {
    const g = this.review.item(this.review.selected);
    const why = this.reason() || undefined;
    if (g && this.review.decide(g.index, action, { method, why })) this.used();
    else this.showSelection();
  }

  acceptBelow() {
    if (this.review.acceptBelow(Number(this.el.belowMm.value), { why: this.reason() || undefined })) this.used();
  }

  history(which) {
    if (this.review[which]()) this.changed();
  }

  changed() {
    this.showSelection();
    this.sync();
  }

  // Sends the decisions; those made meanwhile follow, the latest only.
  async sync() {
    if (this.sending) {
      this.dirty = true;
      return;
    }
    this.sending = true;
    try {
      do {
        this.dirty = false;
        await this.send(this.review.decisions());
      } while (this.dirty);
    } finally {
      this.sending = false;
    }
  }

  // ---------- keys

  installKeys(doc) {
    doc.addEventListener('keydown', (e) => {
      if (!this.view || !this.review.items.length || e.altKey || e.ctrlKey || e.metaKey) return;
      if (isTyping(e.target)) return;
      const key = e.key.toLowerCase();
      const act = {
        n: () => this.selectGap(this.review.step(1), { focus: true }),
        p: () => this.selectGap(this.review.step(-1), { focus: true }),
        a: () => this.decide('accept'),
        r: () => this.decide('reject'),
        z: () => this.history(e.shiftKey ? 'redo' : 'undo'),
        y: () => this.history('redo'),
        escape: () => this.selectGap(null),
      }[key];
      if (!act) return;
      e.preventDefault();
      act();
    });
  }
}
