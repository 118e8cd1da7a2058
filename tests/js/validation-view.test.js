// After a self-validated fill: the gap colours (gap-overview.js) and the
// expected error against gap length (error-plot.js), from the report.
import { describe, expect, it } from 'vitest';
import { classifyGap, expectedErrorMm } from '../../web/src/gap-overview.js';
import { MIN_ERROR_MM, errorCurves, plotColumns } from '../../web/src/error-plot.js';

const score = (method, meanError, length, simulated = 2, maxError = 2 * meanError) => ({
  method,
  meanError,
  maxError,
  simulated,
  length,
});

describe('gap colour by expected error', () => {
  it('uses the chosen method’s score, converted to mm', () => {
    const gap = { method: 'pca', filled: true, expected: [score('spline', 5, 30), score('pca', 0.0015, 30)] };
    expect(expectedErrorMm(gap, 1000).mean).toBeCloseTo(1.5, 12);
    const c = classifyGap(gap, 1000);
    expect(c.key).toBe('good');
    expect(c.mm).toBeCloseTo(1.5, 12);
    expect(c.text).toBe('filled by pca, expected error 1.50 mm (max 3.00 mm; 2 simulated gaps of 30 frames)');
  });

  it('green < 2 mm, amber < 10 mm, red from 10 mm or not filled, grey when not validated', () => {
    const filled = (mean) => ({ method: 'spline', filled: true, expected: [score('spline', mean, 10)] });
    expect(classifyGap(filled(1.999)).key).toBe('good');
    expect(classifyGap(filled(2)).key).toBe('fair');
    expect(classifyGap(filled(9.99)).key).toBe('fair');
    expect(classifyGap(filled(10)).key).toBe('poor');
    // cm file: 0.5 cm = 5 mm
    expect(classifyGap(filled(0.5), 10).key).toBe('fair');
    const unfilled = { method: 'spline', filled: false, reason: 'not filled: needs data on both sides', expected: [] };
    expect(classifyGap(unfilled)).toEqual({ key: 'poor', mm: null, text: 'not filled: needs data on both sides' });
    expect(classifyGap({ method: 'pca', filled: true, expected: [] }).key).toBe('none');
    // a score with no simulated gap is no validation
    expect(classifyGap({ method: 'pca', filled: true, expected: [score('pca', 1, 10, 0)] }).key).toBe('none');
  });
});

describe('expected error against gap length', () => {
  const gaps = [
    { expected: [score('pca', 0.001, 40), score('spline', 0.004, 40), score('linear', 0.01, 40)] },
    // same simulated length again (borrowed): averaged by simulated count
    { expected: [score('pca', 0.004, 40, 1), score('spline', 0.004, 40)] },
    {
      expected: [score('spline', 0.0005, 5), score('pca', 0.002, 5), score('rigid', NaN, 5), score('pattern', 1, 5, 0)],
    },
  ];

  it('one series per method, one x per simulated length, in mm', () => {
    const c = errorCurves(gaps, 1000);
    expect(c.lengths).toEqual([5, 40]);
    expect(c.series.map((s) => s.method)).toEqual(['pca', 'spline', 'linear']);
    const pca = c.series[0];
    expect(pca.values[0]).toBeCloseTo(2, 12);
    expect(pca.values[1]).toBeCloseTo((2 * 1 + 1 * 4) / 3, 12);
    expect(pca.points).toBe(2);
    expect(c.series[1].values).toEqual([0.5, 4]);
    // linear was only scored at 40 frames: no point at 5
    expect(c.series[2].values).toEqual([null, 10]);
  });

  it('no validation, no curves; columns are log-safe', () => {
    expect(errorCurves([{ expected: [] }, {}])).toEqual({ lengths: [], series: [] });
    const cols = plotColumns(errorCurves([{ expected: [score('pca', 0, 3), score('spline', 2, 3)] }]));
    expect(cols).toEqual([[3], [MIN_ERROR_MM], [2]]);
  });
});
