// The review's state without the DOM (web/src/page/review.js): the risk
// order, sorting and filters, stepping through the list, decisions with
// undo and redo, and "accept all below X mm".
import { describe, expect, it } from 'vitest';
import { Review, compareRisk, reviewItems } from '../../web/src/page/review.js';
import { reviewItem } from './review-items.js';

const item = (index, over = {}) => reviewItem(index, `M${index}`, 10 * index, 10 * index + 9, over);

// 0: small; 1: large error × length; 2: a warning; 3: held over the limit; 4: nothing could fill it
const ITEMS = [
  item(0, { expectedMm: 0.5 }),
  item(1, { expectedMm: 4, frames: 100 }),
  item(2, { expectedMm: 0.2, warnings: 1, method: 'spline' }),
  item(3, { expectedMm: 40, overLimit: true, filled: false, held: true, status: 'not-filled', method: 'auto' }),
  item(4, { expectedMm: null, filled: false, status: 'not-filled', method: 'auto', alternatives: [] }),
];

const fresh = () => {
  const r = new Review();
  r.reset(ITEMS.map((g) => ({ ...g })));
  return r;
};

describe('review order and filters', () => {
  it('orders by risk: warnings and over-limit first, then expected error × length, unfillable last', () => {
    expect(fresh().visible()).toEqual([3, 2, 1, 0, 4]);
    expect([...ITEMS].sort(compareRisk).map((g) => g.index)).toEqual([3, 2, 1, 0, 4]);
  });

  it('sorts by a column, again reverses; filters by marker, method and status', () => {
    const r = fresh();
    r.toggleSort('expected');
    expect(r.visible()).toEqual([2, 0, 1, 3, 4]);
    r.toggleSort('expected');
    expect(r.visible()).toEqual([4, 3, 1, 0, 2]);
    r.toggleSort('marker');
    expect(r.visible()).toEqual([0, 1, 2, 3, 4]);
    r.setFilter({ status: 'not-filled' });
    expect(r.visible()).toEqual([3, 4]);
    r.setFilter({ status: '', method: 'spline' });
    expect(r.visible()).toEqual([2]);
    r.setFilter({ method: '', marker: 'M1' });
    expect(r.visible()).toEqual([1]);
    expect(r.choices().method).toEqual(['auto', 'pca', 'spline']);
  });

  it('steps to the next and previous gap listed, and stays at the ends', () => {
    const r = fresh();
    expect(r.step(1)).toBe(3);
    expect(r.step(1)).toBe(2);
    expect(r.step(-1)).toBe(3);
    expect(r.step(-1)).toBe(3);
    r.select(4);
    expect(r.step(1)).toBe(4);
    r.select(null);
    expect(r.step(-1)).toBe(4);
  });
});

describe('review decisions', () => {
  it('decides, undoes and redoes every decision; the list is in gap order', () => {
    const r = fresh();
    expect(r.decide(2, 'reject')).toBe(true);
    expect(r.decide(0, 'choose', { method: 'spline' })).toBe(true);
    expect(r.decisions()).toEqual([
      { gap: 0, action: 'choose', method: 'spline' },
      { gap: 2, action: 'reject' },
    ]);
    expect(r.decide(2, 'reject')).toBe(false); // no change, no undo step
    expect(r.undo()).toBe(true);
    expect(r.decisions()).toEqual([{ gap: 2, action: 'reject' }]);
    expect(r.redo()).toBe(true);
    expect(r.decisions()).toHaveLength(2);
    r.undo();
    r.decide(1, 'no-data');
    expect(r.canRedo).toBe(false); // a new decision drops what could be redone
    expect(r.decisions()).toEqual([
      { gap: 1, action: 'no-data' },
      { gap: 2, action: 'reject' },
    ]);
    r.decide(2, 'keep');
    expect(r.decisions()).toEqual([{ gap: 1, action: 'no-data' }]);
    r.undo();
    r.undo();
    r.undo();
    expect(r.decisions()).toEqual([]);
    expect(r.canUndo).toBe(false);
    expect(r.undo()).toBe(false);
  });

  it('refuses what the core would: accepting a gap nothing filled, choosing a method that did not fill it', () => {
    const r = fresh();
    expect(r.decide(4, 'accept')).toBe(false);
    expect(r.decide(0, 'choose', { method: 'rigid' })).toBe(false);
    expect(r.decide(3, 'accept')).toBe(true); // held back: it can be accepted
    expect(r.decide(4, 'no-data', { why: 'marker off' })).toBe(true);
    expect(r.decisions()).toEqual([
      { gap: 3, action: 'accept' },
      { gap: 4, action: 'no-data', why: 'marker off' },
    ]);
  });

  it('accepts every listed gap below X mm not decided yet, as one undo step', () => {
    const r = fresh();
    r.decide(0, 'reject');
    // 1 (0 is decided, 2 has a warning, 3 is held, 4 has no expectation)
    expect(r.acceptBelow(5)).toBe(1);
    expect(r.decisions().map((d) => [d.gap, d.action])).toEqual([
      [0, 'reject'],
      [1, 'accept'],
    ]);
    r.undo();
    expect(r.decisions()).toEqual([{ gap: 0, action: 'reject' }]);
    expect(r.acceptBelow(NaN)).toBe(0);
  });

  it('a reason goes with a decision, and with each gap accepted below X mm', () => {
    const r = fresh();
    expect(r.decide(0, 'reject', { why: 'a swap' })).toBe(true);
    expect(r.decisions()).toEqual([{ gap: 0, action: 'reject', why: 'a swap' }]);
    // the same action with another reason is a new decision (an undo step)
    expect(r.decide(0, 'reject', { why: 'a ghost' })).toBe(true);
    expect(r.decide(0, 'reject', { why: 'a ghost' })).toBe(false);
    r.undo();
    expect(r.decision(0).why).toBe('a swap');
    expect(r.acceptBelow(5, { why: 'below 5 mm' })).toBe(1);
    expect(r.decisions().map((d) => d.why)).toEqual(['a swap', 'below 5 mm']);
    r.undo();
    expect(r.acceptBelow(5)).toBe(1);
    expect(r.decisions().map((d) => d.why)).toEqual(['a swap', undefined]);
  });

  it('accepts below X mm only written fills without a warning: a held one, even expected at 1 mm, one by one', () => {
    const r = new Review();
    r.reset([
      item(0, { expectedMm: 1 }),
      // held at any estimate (no simulated gap vouches for it): a low expectation says nothing
      item(1, { expectedMm: 1, overLimit: true, filled: false, held: true, status: 'not-filled', method: 'auto' }),
      item(2, { expectedMm: 1, warnings: 2 }),
    ]);
    expect(r.acceptBelow(2)).toBe(1);
    expect(r.decisions()).toEqual([{ gap: 0, action: 'accept' }]);
    expect(r.decide(1, 'accept')).toBe(true); // one by one, it can
  });

  it('update keeps decisions, history and selection; reset clears them', () => {
    const r = fresh();
    r.decide(1, 'reject');
    r.select(1);
    r.update(ITEMS.map((g) => (g.index === 1 ? { ...g, status: 'rejected', expectedMm: null } : g)));
    expect(r.item(1).status).toBe('rejected');
    expect(r.visible()).toEqual([3, 2, 1, 0, 4]); // the fill's risk order still
    expect(r.decisions()).toHaveLength(1);
    expect(r.selected).toBe(1);
    r.reset(ITEMS);
    expect(r.decisions()).toEqual([]);
    expect(r.canUndo).toBe(false);
    expect(r.selected).toBe(null);
  });
});

describe('reviewItems', () => {
  it("reads the page's rows and the fill's gaps", () => {
    const rows = [
      {
        marker: 'A',
        start: 5,
        end: 9,
        frames: 5,
        method: 'pca',
        state: 'rejected',
        expectedMeanMm: null,
        heldExpectedMm: null,
        warnings: ['w'],
      },
    ];
    const now = [{ filled: false, decision: 'rejected' }];
    const base = [{ filled: true, overLimit: false, alternatives: [{ method: 'pca', expectedMeanMm: 1.5, xyz: [] }] }];
    expect(reviewItems(rows, now, base)).toEqual([
      {
        index: 0,
        marker: 'A',
        start: 5,
        end: 9,
        frames: 5,
        method: 'pca',
        status: 'rejected',
        expectedMm: null,
        warnings: 1,
        overLimit: false,
        filled: true,
        held: false,
        alternatives: [{ method: 'pca', expectedMeanMm: 1.5 }],
      },
    ]);
  });
});
