// uPlot columns for one marker: X, Y, Z over time, split into a measured
// series and a filled series (so they can be drawn in different styles), and
// the gap intervals to shade. Pure functions over typed arrays.

function isIncreasing(values) {
  for (let i = 0; i < values.length; i++) {
    if (!Number.isFinite(values[i]) || (i > 0 && values[i] <= values[i - 1])) return false;
  }
  return values.length > 0;
}

// Time of each frame in seconds: the file's time column when present, else
// frame index / rate, else the frame index itself.
export function timeAxis(numFrames, rate, times) {
  const t = new Float64Array(numFrames);
  if (times && times.length === numFrames && isIncreasing(times)) {
    t.set(times);
    return t;
  }
  const r = rate > 0 ? rate : 1;
  for (let f = 0; f < numFrames; f++) t[f] = f / r;
  return t;
}

// Per frame of marker `marker`: 0 = missing, 1 = measured, 2 = filled.
export function sampleKinds(originalXyz, filledXyz, numMarkers, numFrames, marker) {
  const kinds = new Uint8Array(numFrames);
  for (let f = 0; f < numFrames; f++) {
    const p = (f * numMarkers + marker) * 3;
    if (Number.isFinite(originalXyz[p])) kinds[f] = 1;
    else if (filledXyz && Number.isFinite(filledXyz[p])) kinds[f] = 2;
  }
  return kinds;
}

// Gap intervals [t_start, t_end] in seconds for shading: each gap widened by
// half a frame on both sides so one-frame gaps are visible.
export function gapIntervals(gaps, marker, t) {
  const half = t.length > 1 ? (t[t.length - 1] - t[0]) / (t.length - 1) / 2 : 0.5;
  return gaps.filter((g) => g.marker === marker).map((g) => [t[g.start] - half, t[g.end] + half]);
}

// uPlot data: [t, x_meas, x_fill, y_meas, y_fill, z_meas, z_fill]. Missing
// points are null (uPlot breaks the line there). The filled series also
// carries the measured samples bordering each filled run so its line joins
// the measured one instead of floating.
export function markerSeries(originalXyz, filledXyz, numMarkers, numFrames, marker, t) {
  const kinds = sampleKinds(originalXyz, filledXyz, numMarkers, numFrames, marker);
  const source = filledXyz || originalXyz;
  const out = [Array.from(t)];
  for (let axis = 0; axis < 3; axis++) {
    const measured = new Array(numFrames).fill(null);
    const filled = new Array(numFrames).fill(null);
    for (let f = 0; f < numFrames; f++) {
      const v = source[(f * numMarkers + marker) * 3 + axis];
      if (kinds[f] === 1) measured[f] = v;
      else if (kinds[f] === 2) filled[f] = v;
    }
    for (let f = 0; f < numFrames; f++) {
      if (kinds[f] !== 2) continue;
      if (f > 0 && kinds[f - 1] === 1) filled[f - 1] = measured[f - 1];
      if (f + 1 < numFrames && kinds[f + 1] === 1) filled[f + 1] = measured[f + 1];
    }
    out.push(measured, filled);
  }
  return { data: out, kinds };
}

// Frame index nearest to time `time` in the ascending time axis `t`.
export function frameAtTime(t, time) {
  let lo = 0;
  let hi = t.length - 1;
  if (hi < 0) return 0;
  if (time <= t[0]) return 0;
  if (time >= t[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (t[mid] <= time) lo = mid;
    else hi = mid;
  }
  return time - t[lo] <= t[hi] - time ? lo : hi;
}

// Per frame and marker (frames*markers): 0 = missing, 1 = measured, 2 = filled.
export function allSampleKinds(originalXyz, filledXyz, numMarkers, numFrames) {
  const kinds = new Uint8Array(numMarkers * numFrames);
  for (let k = 0; k < kinds.length; k++) {
    const p = k * 3;
    if (Number.isFinite(originalXyz[p])) kinds[k] = 1;
    else if (filledXyz && Number.isFinite(filledXyz[p])) kinds[k] = 2;
  }
  return kinds;
}
