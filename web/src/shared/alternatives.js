// The other candidates' fills of one gap, for the review: what the charts
// draw faintly and the viewer as ghost markers beside the chosen fill. The
// fill keeps every candidate's fill per gap (the report's `alternatives`,
// wasm/convert.cpp); the chosen one is drawn as the fill itself, so it is
// not an alternative. Pure functions, tested in Vitest.

// One colour per method, the same in the charts, the viewer and the legend,
// and none of them the measured blue or the fill orange.
export const ALTERNATIVE_COLORS = {
  pca: '#c58bff',
  pca2013: '#9fb3ff',
  local: '#7be0a0',
  blend: '#ff7fbf',
  spline: '#f2e36b',
  linear: '#ff8a7a',
  rigid: '#80e6e6',
  pattern: '#d6b48c',
};
const OTHER_COLOR = '#c8ccd2';

export const alternativeColor = (method) => ALTERNATIVE_COLORS[method] || OTHER_COLOR;

// The alternatives of report gap `gap` ({marker, start, end, method,
// filled, alternatives}): every candidate's fill except the one written
// (a gap left unfilled, rejected or marked no data has none written, so all
// its candidates are alternatives). -> [{method, expectedMeanMm,
// expectedMaxMm (null when none), color, xyz (length * 3, file units)}]
export function alternativesOf(gap) {
  if (!gap || !Array.isArray(gap.alternatives)) return [];
  const length = gap.end - gap.start + 1;
  return gap.alternatives
    .filter((a) => !(gap.filled && a.method === gap.method))
    .filter((a) => a.xyz && a.xyz.length === length * 3)
    .map((a) => ({
      method: a.method,
      expectedMeanMm: Number.isFinite(a.expectedMeanMm) ? a.expectedMeanMm : null,
      expectedMaxMm: Number.isFinite(a.expectedMaxMm) ? a.expectedMaxMm : null,
      color: alternativeColor(a.method),
      xyz: a.xyz,
    }));
}

// An alternative's line on one chart: the frames of the gap, joined to the
// measured samples on either side (as the fill's own line is), so it reads
// as a way through the gap. `original`: the trial's samples as read
// (frames * markers * 3, NaN = missing); `t`: the time of each frame.
// -> {t: [...], v: [...]} for axis `axis` (0, 1, 2).
export function alternativePath(alt, gap, original, numMarkers, t, axis) {
  const at = (f) => original[(f * numMarkers + gap.marker) * 3 + axis];
  const times = [];
  const values = [];
  const before = gap.start - 1;
  if (before >= 0 && Number.isFinite(at(before))) {
    times.push(t[before]);
    values.push(at(before));
  }
  for (let f = gap.start; f <= gap.end; f++) {
    times.push(t[f]);
    values.push(alt.xyz[(f - gap.start) * 3 + axis]);
  }
  const after = gap.end + 1;
  if (after < t.length && Number.isFinite(at(after))) {
    times.push(t[after]);
    values.push(at(after));
  }
  return { t: times, v: values };
}

// The alternatives' lines for the three charts: [{method, color, paths:
// [x, y, z] of alternativePath}].
export function alternativePaths(alts, gap, original, numMarkers, t) {
  return alts.map((alt) => ({
    method: alt.method,
    color: alt.color,
    paths: [0, 1, 2].map((axis) => alternativePath(alt, gap, original, numMarkers, t, axis)),
  }));
}

// The lowest and highest value of the alternatives on chart `axis` (so its
// scale can hold them), or null when there are none.
export function alternativesRange(lines, axis) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const line of lines)
    for (const v of line.paths[axis].v)
      if (Number.isFinite(v)) {
        if (v < lo) lo = v;
        if (v > hi) hi = v;
      }
  return lo <= hi ? [lo, hi] : null;
}

// Where each alternative puts the marker at frame `frame` (file units), for
// the viewer's ghost markers: only inside the gap, and only finite points.
// -> [{method, color, expectedMeanMm, position: [x, y, z]}]
export function ghostsAt(alts, gap, frame) {
  if (!gap || frame < gap.start || frame > gap.end) return [];
  const k = (frame - gap.start) * 3;
  const out = [];
  for (const alt of alts) {
    const p = [alt.xyz[k], alt.xyz[k + 1], alt.xyz[k + 2]];
    if (p.every(Number.isFinite))
      out.push({ method: alt.method, color: alt.color, expectedMeanMm: alt.expectedMeanMm, position: p });
  }
  return out;
}
