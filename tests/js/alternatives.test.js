// The other candidates of the gap under review (web/src/shared/alternatives.js):
// which are alternatives, their chart lines joined to the measured samples,
// the range the charts must hold, and the ghost markers of a frame.
import { describe, expect, it } from 'vitest';
import {
  alternativeColor,
  alternativePaths,
  alternativesOf,
  alternativesRange,
  ghostsAt,
} from '../../web/src/shared/alternatives.js';

// A gap of marker 1 (of 2) over frames 2-4 of 7; candidates' xyz per frame.
const fillOf = (x) => new Float64Array([x, 10 + x, 20 + x, x + 1, 11 + x, 21 + x, x + 2, 12 + x, 22 + x]);
const GAP = {
  marker: 1,
  start: 2,
  end: 4,
  method: 'pca',
  filled: true,
  alternatives: [
    { method: 'pca', expectedMeanMm: 0.5, expectedMaxMm: 1, xyz: fillOf(100) },
    { method: 'spline', expectedMeanMm: 2.5, expectedMaxMm: NaN, xyz: fillOf(200) },
    { method: 'linear', expectedMeanMm: NaN, expectedMaxMm: NaN, xyz: fillOf(300) },
  ],
};

// 7 frames x 2 markers; marker 1 missing in frames 2-4 and 6.
function original() {
  const xyz = new Float64Array(7 * 2 * 3);
  for (let f = 0; f < 7; f++)
    for (let m = 0; m < 2; m++)
      for (let a = 0; a < 3; a++)
        xyz[(f * 2 + m) * 3 + a] = m === 1 && ((f >= 2 && f <= 4) || f === 6) ? NaN : f + 10 * a;
  return xyz;
}
const T = [0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6];

describe('alternativesOf', () => {
  it('every candidate but the one written, with its colour and expectation (null when none)', () => {
    const alts = alternativesOf(GAP);
    expect(alts.map((a) => a.method)).toEqual(['spline', 'linear']);
    expect(alts[0]).toMatchObject({ expectedMeanMm: 2.5, expectedMaxMm: null, color: alternativeColor('spline') });
    expect(alts[1].expectedMeanMm).toBe(null);
    expect(new Set(['pca', 'spline', 'linear', 'local'].map(alternativeColor)).size).toBe(4);
  });

  it('a gap with nothing written (rejected, no data, held) has every candidate as an alternative', () => {
    expect(alternativesOf({ ...GAP, filled: false }).map((a) => a.method)).toEqual(['pca', 'spline', 'linear']);
  });

  it('none without a gap or alternatives; a fill of the wrong length is left out', () => {
    expect(alternativesOf(null)).toEqual([]);
    expect(alternativesOf({ ...GAP, alternatives: undefined })).toEqual([]);
    const short = { ...GAP, alternatives: [{ method: 'spline', expectedMeanMm: 1, xyz: new Float64Array(6) }] };
    expect(alternativesOf(short)).toEqual([]);
  });
});

describe('the chart lines', () => {
  it('run through the gap and join the measured samples on each side that exist', () => {
    const [spline] = alternativePaths(alternativesOf(GAP), GAP, original(), 2, T);
    expect(spline.method).toBe('spline');
    // X: measured frame 1 (x = 1), the fill at frames 2-4, measured frame 5 (x = 5)
    expect(spline.paths[0]).toEqual({ t: [0.1, 0.2, 0.3, 0.4, 0.5], v: [1, 200, 201, 202, 5] });
    expect(spline.paths[2].v).toEqual([21, 220, 221, 222, 25]);
    // a gap at the trial's start has nothing before it
    const first = { ...GAP, start: 0, end: 2 };
    const [line] = alternativePaths(alternativesOf(first), first, original(), 2, T);
    expect(line.paths[0].t).toEqual([0, 0.1, 0.2]);
  });

  it('their range per axis, for the scale', () => {
    const lines = alternativePaths(alternativesOf(GAP), GAP, original(), 2, T);
    expect(alternativesRange(lines, 0)).toEqual([1, 302]);
    expect(alternativesRange(lines, 1)).toEqual([11, 312]);
    expect(alternativesRange([], 0)).toBe(null);
  });
});

describe('ghostsAt', () => {
  it("each alternative's point at a frame of the gap; none outside it", () => {
    const alts = alternativesOf(GAP);
    expect(ghostsAt(alts, GAP, 3)).toEqual([
      { method: 'spline', color: alternativeColor('spline'), expectedMeanMm: 2.5, position: [201, 211, 221] },
      { method: 'linear', color: alternativeColor('linear'), expectedMeanMm: null, position: [301, 311, 321] },
    ]);
    expect(ghostsAt(alts, GAP, 1)).toEqual([]);
    expect(ghostsAt(alts, GAP, 5)).toEqual([]);
    expect(ghostsAt(alts, null, 3)).toEqual([]);
  });

  it('a point that is not finite is not drawn', () => {
    const xyz = fillOf(0);
    xyz[3] = NaN;
    const alts = alternativesOf({ ...GAP, alternatives: [{ method: 'rigid', expectedMeanMm: 1, xyz }] });
    expect(ghostsAt(alts, GAP, 3)).toEqual([]);
    expect(ghostsAt(alts, GAP, 2)).toHaveLength(1);
  });
});
