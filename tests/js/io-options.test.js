import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { repoRoot } from '../../scripts/web/data.mjs';
import { pathToFileURL } from 'node:url';
import { reportText } from '../../web/src/page/downloads.js';
import { createEngine } from '../../web/src/worker/engine.js';
import { fileFrame, formatMm, gapQuality, gapRows, gapStatus, trialWarnings } from '../../web/src/shared/gaps.js';
import { filledName, reportName, stemOf } from '../../web/src/shared/names.js';
import {
  METHOD_CHOICES,
  buildFillOptions,
  defaultChoice,
  hasZeroTriplets,
  parameterGroups,
  readOf,
  suggestNeighbours,
} from '../../web/src/shared/options.js';
import { chooseUpAxis, mmPerUnit, robustBounds } from '../../web/src/shared/geometry.js';

// The wasm module the page ships, in Node.
let engine = null;
async function moduleEngine() {
  if (!engine) {
    const generated = join(repoRoot, 'web', 'generated');
    const { default: createGapless } = await import(pathToFileURL(join(generated, 'gapless.mjs')).href);
    engine = createEngine(await createGapless({ wasmBinary: readFileSync(join(generated, 'gapless.wasm')) }));
  }
  return engine;
}

const trial = {
  markers: ['A', 'B'],
  rate: 100,
  units: 'mm',
  numFrames: 10,
  frameNumbers: Float64Array.from({ length: 10 }, (_, i) => i + 11),
};
const report = {
  gaps: [
    { marker: 1, start: 2, end: 4, method: 'pca', filled: true, reason: '' },
    { marker: 0, start: 0, end: 0, method: 'linear', filled: false, reason: 'not filled: needs data on both sides' },
  ],
  warnings: [],
  filledCount: 1,
  unfilledCount: 1,
};

describe('names and gap rows', () => {
  it('names the outputs after the input', () => {
    expect(filledName('walk.trc', 'trc')).toBe('walk_filled.trc');
    expect(filledName('my.walk.csv', 'csv')).toBe('my.walk_filled.csv');
    expect(filledName('', 'trc')).toBe('trial_filled.trc');
    expect(reportName('walk.trc')).toBe('walk_filled_report.json');
    expect(stemOf('my.walk.csv')).toBe('my.walk');
    expect(stemOf('lab.v2/walk')).toBe('lab.v2/walk');
    expect(stemOf('.trc')).toBe('trial');
    expect(reportName('')).toBe('trial_filled_report.json');
  });

  it("gap rows use the file's frame numbers and say why a gap was not filled", () => {
    const rows = gapRows(trial, report);
    expect(rows[0]).toMatchObject({
      marker: 'B',
      firstFrame: 13,
      lastFrame: 15,
      frames: 3,
      seconds: 0.03,
      method: 'pca',
      status: 'filled',
    });
    expect(rows[1].status).toBe('not filled: needs data on both sides');
  });

  it('rows carry the expectation in mm, every warning of a gap and what auto held back', () => {
    const m = { ...trial, units: 'm' };
    const rep = {
      gaps: [
        {
          marker: 1,
          start: 2,
          end: 4,
          method: 'pca',
          filled: true,
          reason: '',
          expected: [{ method: 'pca', meanError: 0.002, maxError: 0.004, simulated: 2, length: 3 }],
          expectedMeanMm: 2,
          expectedMaxMm: 4,
          gapWarnings: ['the fill jumps 12 ordinary steps at a border of the gap'],
          overLimit: false,
        },
        {
          marker: 0,
          start: 5,
          end: 9,
          method: 'auto',
          filled: false,
          reason: 'not filled: best candidate pattern expects 40 mm > limit 25 mm',
          expected: [{ method: 'pattern', meanError: 0.04, maxError: 0.09, meanErrorMm: 40, simulated: 2, length: 5 }],
          expectedMeanMm: NaN,
          expectedMaxMm: NaN,
          gapWarnings: [],
          overLimit: true,
          heldMethod: 'pattern',
        },
      ],
      warnings: [
        // the file's frame numbers (this trial counts from 11), as the core names gaps
        'B frames 13-15: filled samples lie more than one range of motion outside the measured range; check this gap',
        // the 0-based start and end are not how the report names a gap
        'B frames 2-4: not this gap',
      ],
      filledCount: 1,
      unfilledCount: 1,
    };
    const rows = gapRows(m, rep);
    expect(rows[0]).toMatchObject({ expectedMeanMm: 2, expectedMaxMm: 4, overLimit: false, state: 'filled' });
    expect(rows[0].warnings).toEqual([
      'the fill jumps 12 ordinary steps at a border of the gap',
      'filled samples lie more than one range of motion outside the measured range; check this gap',
    ]);
    expect(rows[1]).toMatchObject({
      expectedMeanMm: null,
      overLimit: true,
      heldMethod: 'pattern',
      heldExpectedMm: 40,
      state: 'not-filled',
    });
  });

  it("rows take the frame numbers of the core's report when it is given", () => {
    const core = {
      gaps: [
        { marker: 'B', start: 2, end: 4, first_frame: 113, last_frame: 115 },
        { marker: 'A', start: 0, end: 0, first_frame: 111, last_frame: 111 },
      ],
    };
    expect(gapRows(trial, report, core).map((r) => [r.firstFrame, r.lastFrame])).toEqual([
      [113, 115],
      [111, 111],
    ]);
    // a report of other gaps is not used
    expect(gapRows(trial, report, { gaps: [core.gaps[1]] }).map((r) => r.firstFrame)).toEqual([13, 11]);
  });

  it("rows carry the reason the core recorded with a user's review decision ('' for none)", () => {
    const core = {
      gaps: [
        {
          marker: 'B',
          start: 2,
          end: 4,
          first_frame: 113,
          last_frame: 115,
          decided_by: 'user',
          decision_why: 'a swap',
        },
        { marker: 'A', start: 0, end: 0, first_frame: 111, last_frame: 111, decided_by: 'user' },
      ],
    };
    expect(gapRows(trial, report, core).map((r) => r.why)).toEqual(['a swap', '']);
    // auto's own why (its choice) is not the user's reason
    const auto = { gaps: core.gaps.map((g) => ({ ...g, decided_by: 'auto', decision_why: 'blend expects 1 mm' })) };
    expect(gapRows(trial, report, auto).map((r) => r.why)).toEqual(['', '']);
    expect(gapRows(trial, report).map((r) => r.why)).toEqual(['', '']);
  });

  it("the file's frame numbers, else the frame's index + 1, as the core numbers them", () => {
    expect(fileFrame(new Float64Array([101, 102, 103]), 3, 1)).toBe(102);
    expect(fileFrame(new Float64Array([101, NaN, 103]), 3, 1)).toBe(2);
    expect(fileFrame(new Float64Array([101, 102]), 3, 1)).toBe(2);
    expect(fileFrame(null, 3, 2)).toBe(3);
  });

  it('expected errors are shown in mm, with the unit', () => {
    expect(formatMm(0.2712)).toBe('0.27 mm');
    expect(formatMm(12)).toBe('12.00 mm');
    expect(formatMm(null)).toBe('—');
    expect(formatMm(NaN)).toBe('—');
  });

  it('gap hooks: the status a decision gives, and a quality that is never good with a warning or over the limit', () => {
    expect(gapStatus({ filled: true })).toBe('filled');
    expect(gapStatus({ filled: false })).toBe('not-filled');
    expect(gapStatus({ filled: false, decision: 'rejected' })).toBe('rejected');
    expect(gapStatus({ filled: false, decision: 'no-data' })).toBe('no-data');
    expect(gapStatus({ filled: true, decision: 'accepted' })).toBe('accepted');
    expect(gapStatus({ filled: true, decision: 'chosen' })).toBe('filled');
    expect(gapStatus({ filled: true, gapWarnings: ['accepted over the limit: pca expects 30 mm > limit 25 mm'] })).toBe(
      'accepted',
    );
    expect(gapQuality({ filled: false }, 'poor')).toBe('unfilled');
    expect(gapQuality({ filled: false, overLimit: true }, 'held')).toBe('unfilled');
    expect(gapQuality({ filled: true }, 'good')).toBe('good');
    expect(gapQuality({ filled: true }, 'fair')).toBe('fair');
    expect(gapQuality({ filled: true }, 'poor')).toBe('poor');
    expect(gapQuality({ filled: true }, 'none')).toBe('fair');
    expect(gapQuality({ filled: true, overLimit: true }, 'good')).toBe('poor');
  });
});

describe("the JSON report: the core's", () => {
  it('is downloaded as the core wrote it, pretty-printed; only an empty output is named', () => {
    const core =
      '{"tool":"gapless","file":"walk.trc","output":"","gaps":[{"marker":"B","first_frame":13,"expected_mean_mm":0.25}],"fill_ms":1.5}\n';
    const text = reportText(core, 'walk_filled.trc');
    expect(text).toBe(JSON.stringify({ ...JSON.parse(core), output: 'walk_filled.trc' }, null, 2) + '\n');
    expect(Object.keys(JSON.parse(text))).toEqual(['tool', 'file', 'output', 'gaps', 'fill_ms']);
    expect(JSON.parse(reportText(core.replace('"output":""', '"output":"mine.trc"'), 'x.trc')).output).toBe('mine.trc');
  });

  it("has the core's keys, per gap and for the file (the wasm module)", async () => {
    const engine = await moduleEngine();
    // frames numbered from 11; A missing in frame 13; in metres
    const rows = Array.from({ length: 6 }, (_, f) =>
      [f + 11, f / 100, ...(f === 2 ? ['', '', ''] : [f / 100, 0.5, 1]), 0.1, f / 50, 1, 0.2, 0.3, f / 40].join('\t'),
    );
    const trc =
      'PathFileType\t4\t(X/Y/Z)\tm.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n100\t100\t6\t3\tm\n' +
      'Frame#\tTime\tA\t\t\tB\t\t\tC\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\tX3\tY3\tZ3\n' +
      rows.join('\n') +
      '\n';
    const result = engine.fill(trc, { method: 'linear' }, null, { file: 'm.trc' });
    const report = JSON.parse(reportText(result.reportJson, filledName('m.trc', result.extension)));
    expect(report).toMatchObject({ tool: 'gapless', file: 'm.trc', output: 'm_filled.trc', units: 'm', filled: 1 });
    for (const key of [
      'markers',
      'frames',
      'rate',
      'method',
      'options',
      'not_filled',
      'gaps',
      'filled_ranges',
      'warnings',
    ])
      expect(report, key).toHaveProperty(key);
    expect(report.filled_ranges).toEqual({ A: [[13, 13]] });
    expect(report.gaps.length).toBe(1);
    const gap = report.gaps[0];
    expect(gap).toMatchObject({
      marker: 'A',
      start: 2,
      end: 2,
      first_frame: 13,
      last_frame: 13,
      status: 'filled',
      method: 'linear',
    });
    for (const key of [
      'expected_mean_mm',
      'expected_max_mm',
      'warnings',
      'decided_by',
      'over_limit',
      'jump_start',
      'jump_end',
      'expected',
    ])
      expect(gap, key).toHaveProperty(key);
    // no camelCase key of the page's old report anywhere
    expect(JSON.stringify(report)).not.toMatch(/"(firstFrame|expectedMeanMm|notFilled|fillMs|heldMethod)"/);
  });
});

// The published parameters, as the core's defaults() gives them (under the
// option keys the page sends).
const PUBLISHED = {
  sigmaMm: 200,
  gappedWeight: 0.02,
  minCumSv: 0.99,
  basis: 'reference',
  distalThreshold: 0.5,
  nearWeight: 10,
  secondWeight: 5,
  numPcs: 40,
};

describe('fill options', () => {
  it('PCA R2 with its published parameters (the core defaults)', () => {
    expect(buildFillOptions('pca-r2', {}, PUBLISHED)).toEqual({
      method: 'pca',
      strategy: 'r2',
      sigmaMm: 200,
      gappedWeight: 0.02,
      minCumSv: 0.99,
      basis: 'reference',
      distalThreshold: 0.5,
    });
    expect(buildFillOptions('nonsense', {}, { method: 'auto' }).method).toBe('auto'); // the core's default
    // auto's pca candidate, run alone
    expect(buildFillOptions('pca-r2-auto', {}, PUBLISHED)).toEqual({
      method: 'pca',
      strategy: 'r2',
      pcaAsAuto: true,
      sigmaMm: 200,
      gappedWeight: 0.02,
      minCumSv: 0.99,
      basis: 'reference',
      distalThreshold: 0.5,
    });
    expect(buildFillOptions('local', {}, PUBLISHED)).toEqual({ method: 'local' });
    expect(buildFillOptions('blend', {}, PUBLISHED)).toEqual({ method: 'blend' });
  });

  it('pca2013 carries the neighbour lists and weights', () => {
    expect(
      buildFillOptions('pca2013', { near: ['A'], second: ['B', 'C'], nearWeight: '8', numPcs: '12' }, PUBLISHED),
    ).toEqual({
      method: 'pca2013',
      near: ['A'],
      second: ['B', 'C'],
      nearWeight: 8,
      secondWeight: 5,
      numPcs: 12,
    });
    expect(buildFillOptions('linear')).toEqual({ method: 'linear' });
    expect(parameterGroups('pca-r1')).toEqual(['pca', 'validate']);
    expect(parameterGroups('spline')).toEqual(['validate']);
    expect(parameterGroups('auto')).toEqual([]);
    expect(buildFillOptions('auto', { validate: true })).toEqual({ method: 'auto' });
    expect(buildFillOptions('rigid', { validate: true })).toEqual({ method: 'rigid', validate: true });
  });

  it("the form's values; a field left empty or unreadable takes the core's default; with none, nothing is sent", () => {
    expect(
      buildFillOptions('pca-r1', { sigmaMm: '150', gappedWeight: '', minCumSv: 'x', basis: 'invariant' }, PUBLISHED),
    ).toEqual({ method: 'pca', strategy: 'r1', sigmaMm: 150, gappedWeight: 0.02, minCumSv: 0.99, basis: 'invariant' });
    // no defaults (a module that gives none): the core's own apply
    expect(buildFillOptions('pca-r2', { sigmaMm: '', basis: '' })).toEqual({ method: 'pca', strategy: 'r2' });
    expect(buildFillOptions('pca2013', { numPcs: '12.4' })).toEqual({
      method: 'pca2013',
      near: [],
      second: [],
      numPcs: 12,
    });
    expect(buildFillOptions('nonsense')).toEqual({});
    expect(buildFillOptions('', { maxExpectedErrorMm: '5' })).toEqual({ maxExpectedErrorMm: 5 });
  });

  it('self-validation: the checkbox when it is decided, else the core default; never for auto', () => {
    expect(buildFillOptions('rigid', { validate: false }, { validate: true })).toEqual({
      method: 'rigid',
      validate: false,
    });
    expect(buildFillOptions('rigid', { validate: null }, { validate: true })).toEqual({
      method: 'rigid',
      validate: true,
    });
    expect(buildFillOptions('rigid', { validate: null })).toEqual({ method: 'rigid' });
    expect(buildFillOptions('auto', { validate: false }, { validate: true })).toEqual({ method: 'auto' });
  });

  it("auto's ceiling is passed when it is a positive number, otherwise the core's default holds", () => {
    expect(buildFillOptions('auto', { maxExpectedErrorMm: '12.5' })).toEqual({
      method: 'auto',
      maxExpectedErrorMm: 12.5,
    });
    expect(buildFillOptions('auto', { maxExpectedErrorMm: '' })).toEqual({ method: 'auto' });
    expect(buildFillOptions('auto', { maxExpectedErrorMm: '0' })).toEqual({ method: 'auto' });
    expect(buildFillOptions('auto', { maxExpectedErrorMm: '' }, { maxExpectedErrorMm: 25 })).toEqual({
      method: 'auto',
      maxExpectedErrorMm: 25,
    });
  });

  it("the selector's default is the core's method (and strategy)", () => {
    expect(defaultChoice({ method: 'auto' })).toBe('auto');
    expect(defaultChoice({ method: 'pca', strategy: 'r1' })).toBe('pca-r1');
    expect(defaultChoice({ method: 'pca', strategy: 'r2' })).toBe('pca-r2');
    expect(defaultChoice({ method: 'pca2013', strategy: 'r2' })).toBe('pca2013');
    expect(defaultChoice({})).toBe(null);
    expect(defaultChoice(undefined)).toBe(null);
  });

  it('index.html holds no default of its own: every option field is empty until the core says', () => {
    const html = readFileSync(join(repoRoot, 'web', 'index.html'), 'utf8');
    const ids = [
      'p-sigma',
      'p-gapped-weight',
      'p-min-cum-sv',
      'p-distal',
      'p-near-weight',
      'p-second-weight',
      'p-num-pcs',
      'max-expected-error',
      'p-validate',
    ];
    for (const id of ids) {
      const tag = html.match(new RegExp(`<input[^>]*\\bid="${id}"[^>]*>`));
      expect(tag, id).toBeTruthy();
      expect(tag[0], id).not.toMatch(/\bvalue=|\bchecked\b/);
    }
    const basis = html.match(/<select id="p-basis">([^]*?)<\/select>/)[1];
    expect(basis).not.toMatch(/\bselected\b/);
    expect(html.match(/<select id="method-select"[^>]*>([^]*?)<\/select>/)[1].trim()).toBe('');
  });

  it("every choice, with the module's defaults() (every default of the core's option table), gives options the core takes", async () => {
    const engine = await moduleEngine();
    const defaults = engine.defaults();
    expect(defaults).toMatchObject({ method: 'auto', validate: true, sigmaMm: 200, maxExpectedErrorMm: 25 });
    expect(defaultChoice(defaults)).toBe('auto');
    const trc =
      'PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n100\t100\t6\t3\tmm\n' +
      'Frame#\tTime\tA\t\t\tB\t\t\tC\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\tX3\tY3\tZ3\n' +
      [0, 1, 2, 3, 4, 5]
        .map((f) => [f + 1, f / 100, ...(f === 2 ? ['', '', ''] : [f, 1, 2]), 5, f, 1, 2, 3, f].join('\t'))
        .join('\n') +
      '\n';
    for (const { value } of METHOD_CHOICES) {
      const options = buildFillOptions(value, {}, defaults);
      // only the core's keys, of the core's types: read_options refuses anything else
      for (const key of Object.keys(options)) expect(defaults, `${value}: ${key}`).toHaveProperty(key);
      if (value !== 'auto') expect(options.validate, value).toBe(true);
      expect(() => engine.fill(trc, options), value).not.toThrow();
    }
    expect(() => engine.fill(trc, { sigma: 200 })).toThrow(/unknown option "sigma"/);
  });

  it('suggests the nearest markers as neighbours', () => {
    // marker 0 at x=0, 1 at x=10, 2 at x=20, 3 at x=5, over 3 frames
    const xs = [0, 10, 20, 5];
    const xyz = new Float64Array(3 * 4 * 3);
    for (let f = 0; f < 3; f++) xs.forEach((x, i) => (xyz[(f * 4 + i) * 3] = x));
    expect(suggestNeighbours(xyz, 4, 3, 0, 1, 2)).toEqual({ near: [3], second: [1, 2] });
  });
});

describe("the report's notes about the whole trial", () => {
  it('are the warnings that name no gap', () => {
    const w = [
      'no marker is measured in every frame: each PCA centres on the markers it uses',
      'LKNE frames 12-40: filled samples lie more than one range of motion outside the measured range',
      'LKNE frames: a name with no range is about the trial',
      'R KNE frames 1-2: a name with a space',
    ];
    expect(trialWarnings(w, ['LKNE', 'R KNE'])).toEqual([w[0], w[2]]);
    expect(trialWarnings(undefined, [])).toEqual([]);
  });
});

describe('how files are read', () => {
  it('passes only a true zerosMissing', () => {
    expect(readOf()).toEqual({ zerosMissing: false });
    expect(readOf({ zerosMissing: true })).toEqual({ zerosMissing: true });
    expect(readOf({ zerosMissing: 'true', other: 1 })).toEqual({ zerosMissing: false });
  });

  it('offers "0, 0, 0 is a gap" for a TRC with a marker exactly at the origin', () => {
    const xyz = Float64Array.from([1, 2, 3, 0, 0, 0.5, 4, 5, 6, 0, 0, 0]);
    expect(hasZeroTriplets({ format: 'trc', xyz })).toBe(true);
    expect(hasZeroTriplets({ format: 'c3d', xyz })).toBe(false); // C3D reads them as gaps anyway
    expect(hasZeroTriplets({ format: 'trc', xyz: xyz.slice(0, 9) })).toBe(false); // 0, 0, 0.5 is a position
    expect(hasZeroTriplets({ format: 'trc', xyz: Float64Array.from([NaN, NaN, NaN]) })).toBe(false);
    expect(hasZeroTriplets(null)).toBe(false);
  });
});

describe('geometry', () => {
  function standing(upAxis, frames = 50) {
    // 4 markers: feet at 0, knees at 500, hip 900, head 1700 along the up axis;
    // the body walks 3 m along a horizontal axis over the trial.
    const heights = [0, 500, 900, 1700];
    const xyz = new Float64Array(frames * 4 * 3);
    for (let f = 0; f < frames; f++) {
      heights.forEach((h, i) => {
        const p = (f * 4 + i) * 3;
        xyz[p] = (3000 * f) / frames + (i % 2) * 100;
        xyz[p + (upAxis === 'z' ? 2 : 1)] = h;
        xyz[p + (upAxis === 'z' ? 1 : 2)] = (i % 2) * 150;
      });
    }
    return xyz;
  }
  it("chooses Y-up or Z-up from the body's height", () => {
    expect(chooseUpAxis(standing('y'), 4, 50)).toBe('y');
    expect(chooseUpAxis(standing('z'), 4, 50)).toBe('z');
  });
  it('units and bounds', () => {
    expect(mmPerUnit('m')).toBe(1000);
    expect(mmPerUnit('mm')).toBe(1);
    expect(mmPerUnit('cm')).toBe(10);
    // the core's table (core/src/trial.cpp; the same list in test_trc.cpp)
    const table = {
      ' Metres ': 1000,
      meters: 1000,
      METER: 1000,
      Centimetres: 10,
      in: 25.4,
      Inches: 25.4,
      millimeter: 1,
    };
    for (const [u, mm] of Object.entries(table)) expect(mmPerUnit(u), u).toBe(mm);
    for (const u of ['furlong', '', 'mmm', 'm m', 'constructor', 'toString']) expect(mmPerUnit(u), u).toBe(1);
    const b = robustBounds(new Float64Array([NaN, NaN, NaN, 1, 2, 3, 4, 5, 6]));
    expect(b.min).toEqual([1, 2, 3]);
    expect(b.max).toEqual([4, 5, 6]);
  });
});
