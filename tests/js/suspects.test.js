// The suspect frames' rows (web/src/page/suspects-panel.js suspectRows):
// the report's runs with the file's frame numbers, from the core's JSON
// report when it matches, else from the trial's frame numbers.
import { describe, expect, it } from 'vitest';
import { suspectRows } from '../../web/src/page/suspects-panel.js';

const trial = {
  markers: ['A', 'B', 'C'],
  numFrames: 50,
  frameNumbers: Float64Array.from({ length: 50 }, (_, i) => 201 + i),
};
const suspects = [
  { marker: 1, start: 10, end: 14, maxMm: 41.6123, typicalMm: 2.2101 },
  { marker: 2, start: 30, end: 30, maxMm: 25, typicalMm: 1 },
];

describe('suspectRows', () => {
  it("takes the core report's frame numbers and keeps the distances as they are", () => {
    const core = [
      { marker: 'B', start: 10, end: 14, first_frame: 1011, last_frame: 1015 },
      { marker: 'C', start: 30, end: 30, first_frame: 1031, last_frame: 1031 },
    ];
    expect(suspectRows(trial, suspects, core)).toEqual([
      {
        marker: 1,
        name: 'B',
        start: 10,
        end: 14,
        first: 1011,
        last: 1015,
        frames: 5,
        maxMm: 41.6123,
        typicalMm: 2.2101,
      },
      { marker: 2, name: 'C', start: 30, end: 30, first: 1031, last: 1031, frames: 1, maxMm: 25, typicalMm: 1 },
    ]);
  });

  it("falls back to the trial's frame numbers; none without suspects", () => {
    const rows = suspectRows(trial, suspects, [{ start: 99, end: 99, first_frame: 1, last_frame: 1 }]);
    expect(rows.map((r) => [r.first, r.last])).toEqual([
      [211, 215],
      [231, 231],
    ]);
    expect(suspectRows(trial, undefined)).toEqual([]);
  });
});
