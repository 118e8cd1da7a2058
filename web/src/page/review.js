// The review of a fill, without the DOM: the user's decision per gap, undo
// and redo over every decision, the gap list's order (by risk unless a
// column is chosen) and its filters, and the selected gap. review-panel.js
// draws it and sends decisions() to the worker (the core applies them to the
// fill, always starting from the fill: the whole list is sent each time).
//
// A gap is an item: {index (into the fill's report.gaps), marker (its name),
// start, end (0-based, inclusive), frames, method, status (data-status:
// filled | not-filled | rejected | accepted | no-data), expectedMm (the
// fill's expected mean error, null if none), warnings (a count), overLimit,
// filled (by the fill), held (auto held a fill back: it can be accepted),
// alternatives ([{method, expectedMeanMm}])}.

// The actions a decision can take (the core's, shared/protocol.js); 'keep'
// is auto's outcome, i.e. no decision.
export const ACTIONS = ['keep', 'accept', 'reject', 'no-data', 'choose'];

// The columns the list can be sorted by, and each one's value.
const SORT_VALUES = {
  marker: (g) => g.marker,
  start: (g) => g.start,
  end: (g) => g.end,
  frames: (g) => g.frames,
  method: (g) => g.method,
  status: (g) => g.status,
  expected: (g) => (g.expectedMm == null ? Infinity : g.expectedMm),
  warnings: (g) => g.warnings,
};
export const SORT_KEYS = ['risk', ...Object.keys(SORT_VALUES)];

// How risky a gap's fill is, for the default order (higher first): gaps
// with a warning or over the limit first, then by expected error × length;
// gaps nothing could fill (no expectation) last.
export function riskOf(g) {
  const flagged = g.warnings > 0 || g.overLimit ? 1 : 0;
  const size = g.expectedMm == null ? -1 : g.expectedMm * g.frames;
  return { flagged, size };
}

// `risk(g)`: a gap's risk (riskOf, by default of the item itself).
export function compareRisk(a, b, risk = riskOf) {
  const ra = risk(a);
  const rb = risk(b);
  return rb.flagged - ra.flagged || rb.size - ra.size || a.index - b.index;
}

function compareBy(key, dir, risk) {
  if (key === 'risk') return (a, b) => dir * compareRisk(a, b, risk);
  const value = SORT_VALUES[key];
  return (a, b) => {
    const x = value(a);
    const y = value(b);
    const c = typeof x === 'string' ? x.localeCompare(y) : x < y ? -1 : x > y ? 1 : 0;
    return dir * c || a.index - b.index;
  };
}

// One decision as the core takes it.
const copy = (d) => ({ ...d });

export class Review {
  constructor() {
    this.reset([]);
  }

  // A new fill: its gaps, no decisions, no history, the risk order. The
  // risk is the fill's: a decision does not move its gap in that order.
  reset(items) {
    this.items = items;
    this.risks = new Map(items.map((g) => [g.index, riskOf(g)]));
    this.byGap = new Map(); // index -> {gap, action, method?, why?}
    this.undoStack = [];
    this.redoStack = [];
    this.sort = { key: 'risk', dir: 1 };
    this.filter = { marker: '', method: '', status: '' };
    this.selected = null;
  }

  // The same fill's gaps after a review (their status and method change;
  // decisions, history, order and filters stay).
  update(items) {
    this.items = items;
  }

  item(index) {
    return this.items.find((g) => g.index === index) || null;
  }

  // ---------- order and filters

  // Clicking a column: sorted by it, again reverses it.
  toggleSort(key) {
    if (!SORT_KEYS.includes(key)) return;
    this.sort = this.sort.key === key ? { key, dir: -this.sort.dir } : { key, dir: 1 };
  }

  setFilter(part) {
    this.filter = { ...this.filter, ...part };
  }

  matches(g) {
    const f = this.filter;
    return (
      (!f.marker || g.marker === f.marker) &&
      (!f.method || g.method === f.method) &&
      (!f.status || g.status === f.status)
    );
  }

  // The gaps listed, in order: their indices.
  visible() {
    return this.items
      .filter((g) => this.matches(g))
      .sort(compareBy(this.sort.key, this.sort.dir, (g) => this.risks.get(g.index) || riskOf(g)))
      .map((g) => g.index);
  }

  // What the filters can choose from.
  choices() {
    const uniq = (f) => [...new Set(this.items.map(f))].sort();
    return { marker: uniq((g) => g.marker), method: uniq((g) => g.method), status: uniq((g) => g.status) };
  }

  // ---------- selection

  select(index) {
    this.selected = index == null || !this.item(index) ? null : index;
    return this.selected;
  }

  // The next (+1) or previous (-1) gap listed; from none, the first (or
  // last). Stays on the last (first). -> the index selected, or null.
  step(by) {
    const list = this.visible();
    if (!list.length) return null;
    const at = list.indexOf(this.selected);
    const next = at < 0 ? (by > 0 ? 0 : list.length - 1) : Math.min(list.length - 1, Math.max(0, at + by));
    return this.select(list[next]);
  }

  // ---------- decisions

  decision(index) {
    return this.byGap.get(index) || null;
  }

  // The list the core takes, in gap order.
  decisions() {
    return [...this.byGap.values()].sort((a, b) => a.gap - b.gap).map(copy);
  }

  // Whether `action` (with `method` for choose) can be taken on gap
  // `index`: accept a fill auto wrote or held back, choose a candidate that
  // filled it.
  can(index, action, method) {
    const g = this.item(index);
    if (!g || !ACTIONS.includes(action)) return false;
    if (action === 'accept') return g.filled || g.held;
    if (action === 'choose') return g.alternatives.some((a) => a.method === method);
    return true;
  }

  // The decision `action` on gap `index` would make (null: none).
  made(index, action, method, why) {
    if (action === 'keep') return null;
    const d = { gap: index, action };
    if (action === 'choose') d.method = method;
    if (why) d.why = why;
    return d;
  }

  // Decides gap `index` (an undo step). -> whether anything changed.
  decide(index, action, { method, why } = {}) {
    return this.decideMany([{ index, action, method, why }]);
  }

  // Several decisions as one undo step ([{index, action, method?, why?}]);
  // those that cannot be taken are skipped. -> whether anything changed.
  decideMany(list) {
    const next = new Map(this.byGap);
    for (const { index, action, method, why } of list) {
      if (!this.can(index, action, method)) continue;
      const d = this.made(index, action, method, why);
      if (d) next.set(index, d);
      else next.delete(index);
    }
    if (sameDecisions(next, this.byGap)) return false;
    this.undoStack.push(this.byGap);
    this.redoStack = [];
    this.byGap = next;
    return true;
  }

  // Accepts every listed gap not decided yet whose written fill is
  // expected below `mm` and carries no warning, each with `why` when given.
  // A fill auto held back, or one with a warning, is accepted one by one:
  // its expectation alone does not vouch for it (a fill held at any estimate
  // can expect 1 mm). -> how many.
  acceptBelow(mm, { why } = {}) {
    if (!Number.isFinite(mm)) return 0;
    const list = this.visible()
      .map((i) => this.item(i))
      .filter((g) => !this.byGap.has(g.index) && g.expectedMm != null && g.expectedMm < mm)
      .filter((g) => !g.held && g.warnings === 0)
      .filter((g) => this.can(g.index, 'accept'))
      .map((g) => ({ index: g.index, action: 'accept', why }));
    return this.decideMany(list) ? list.length : 0;
  }

  get canUndo() {
    return this.undoStack.length > 0;
  }

  get canRedo() {
    return this.redoStack.length > 0;
  }

  undo() {
    if (!this.canUndo) return false;
    this.redoStack.push(this.byGap);
    this.byGap = this.undoStack.pop();
    return true;
  }

  redo() {
    if (!this.canRedo) return false;
    this.undoStack.push(this.byGap);
    this.byGap = this.redoStack.pop();
    return true;
  }
}

function sameDecisions(a, b) {
  if (a.size !== b.size) return false;
  for (const [k, d] of a) {
    const e = b.get(k);
    if (!e || e.action !== d.action || e.method !== d.method || e.why !== d.why) return false;
  }
  return true;
}

// A fill's gaps as review items: `rows` from shared/gaps.js gapRows (the
// page's reading of the report), `gaps` the report's own, `base` the gaps of
// the fill itself (before any decision: what can be accepted or chosen).
export function reviewItems(rows, gaps, base = gaps) {
  return rows.map((r, i) => {
    const g = gaps[i];
    const b = base[i] || g;
    return {
      index: i,
      marker: r.marker,
      start: r.start,
      end: r.end,
      frames: r.frames,
      method: r.method,
      status: r.state,
      expectedMm: r.expectedMeanMm ?? r.heldExpectedMm,
      warnings: r.warnings.length,
      overLimit: !!b.overLimit,
      filled: !!b.filled,
      held: !b.filled && !!b.heldMethod,
      alternatives: (b.alternatives || []).map((a) => ({ method: a.method, expectedMeanMm: a.expectedMeanMm })),
    };
  });
}
