// Scene geometry decisions made from the data alone: which axis is vertical
// and how big the capture volume is. Pure functions, tested in Vitest.

// Millimetres per file unit (as core/trial.cpp's mm_per_unit: the same
// table; 1 when unknown).
const UNITS = {
  mm: 1,
  millimeter: 1,
  millimeters: 1,
  millimetre: 1,
  millimetres: 1,
  cm: 10,
  centimeter: 10,
  centimeters: 10,
  centimetre: 10,
  centimetres: 10,
  m: 1000,
  meter: 1000,
  meters: 1000,
  metre: 1000,
  metres: 1000,
  in: 25.4,
  inch: 25.4,
  inches: 25.4,
};
export function mmPerUnit(units) {
  const u = String(units || '')
    .replace(/^[\s\0]+|[\s\0]+$/g, '')
    .toLowerCase();
  return Object.hasOwn(UNITS, u) ? UNITS[u] : 1;
}

function median(values) {
  if (!values.length) return 0;
  const s = Float64Array.from(values).sort();
  return s[Math.floor(s.length / 2)];
}

// 'y' or 'z': the axis along which a body is tallest. Per sampled frame, the
// spread of the present markers along Y and along Z; the median over frames
// decides (a person is taller than wide in every frame, while walking moves
// the whole body far along a horizontal axis over time). With fewer than two
// markers per frame, the axis that moves least over the trial is vertical.
export function chooseUpAxis(xyz, numMarkers, numFrames, maxFrames = 200) {
  const step = Math.max(1, Math.floor(numFrames / maxFrames));
  const spreadY = [];
  const spreadZ = [];
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (let f = 0; f < numFrames; f += step) {
    let minY = Infinity,
      maxY = -Infinity,
      minZ = Infinity,
      maxZ = -Infinity,
      n = 0;
    for (let i = 0; i < numMarkers; i++) {
      const p = (f * numMarkers + i) * 3;
      const x = xyz[p],
        y = xyz[p + 1],
        z = xyz[p + 2];
      if (!Number.isFinite(x) || !Number.isFinite(y) || !Number.isFinite(z)) continue;
      n++;
      if (y < minY) minY = y;
      if (y > maxY) maxY = y;
      if (z < minZ) minZ = z;
      if (z > maxZ) maxZ = z;
      const c = [x, y, z];
      for (let a = 0; a < 3; a++) {
        if (c[a] < lo[a]) lo[a] = c[a];
        if (c[a] > hi[a]) hi[a] = c[a];
      }
    }
    if (n >= 2) {
      spreadY.push(maxY - minY);
      spreadZ.push(maxZ - minZ);
    }
  }
  const sy = median(spreadY);
  const sz = median(spreadZ);
  if (sy > 1e-9 || sz > 1e-9) return sz > sy ? 'z' : 'y';
  const ry = hi[1] - lo[1];
  const rz = hi[2] - lo[2];
  if (!Number.isFinite(ry) || !Number.isFinite(rz)) return 'y';
  return rz < ry ? 'z' : 'y';
}

// Robust bounds of all present samples (0.1th..99.9th percentile per axis, so a
// few stray reconstructions do not shrink the figure to a dot).
export function robustBounds(xyz, maxSamples = 20000) {
  const n = Math.floor(xyz.length / 3);
  const step = Math.max(1, Math.floor(n / maxSamples));
  const axes = [[], [], []];
  for (let s = 0; s < n; s += step) {
    const p = s * 3;
    if (!Number.isFinite(xyz[p]) || !Number.isFinite(xyz[p + 1]) || !Number.isFinite(xyz[p + 2])) continue;
    for (let a = 0; a < 3; a++) axes[a].push(xyz[p + a]);
  }
  if (!axes[0].length) return { min: [-1, -1, -1], max: [1, 1, 1], empty: true };
  const min = [];
  const max = [];
  for (let a = 0; a < 3; a++) {
    const sorted = Float64Array.from(axes[a]).sort();
    min.push(sorted[Math.floor(0.001 * (sorted.length - 1))]);
    max.push(sorted[Math.ceil(0.999 * (sorted.length - 1))]);
  }
  return { min, max, empty: false };
}

// Per frame, the centroid of the markers `indices` present in that frame
// (the pelvis, for a camera that follows the body): Float64Array of
// numFrames*3. A frame where none of them is present takes the nearest frame
// that has one (before it, else after it). -> null when no frame has any.
export function centroidTrack(xyz, numMarkers, numFrames, indices) {
  const track = new Float64Array(numFrames * 3).fill(NaN);
  let any = false;
  for (let f = 0; f < numFrames; f++) {
    let sx = 0,
      sy = 0,
      sz = 0,
      n = 0;
    for (const i of indices) {
      const p = (f * numMarkers + i) * 3;
      const x = xyz[p],
        y = xyz[p + 1],
        z = xyz[p + 2];
      if (!Number.isFinite(x) || !Number.isFinite(y) || !Number.isFinite(z)) continue;
      sx += x;
      sy += y;
      sz += z;
      n++;
    }
    if (!n) continue;
    track[f * 3] = sx / n;
    track[f * 3 + 1] = sy / n;
    track[f * 3 + 2] = sz / n;
    any = true;
  }
  if (!any) return null;
  let last = -1;
  for (let f = 0; f < numFrames; f++) {
    if (Number.isFinite(track[f * 3])) last = f;
    else if (last >= 0) for (let a = 0; a < 3; a++) track[f * 3 + a] = track[last * 3 + a];
  }
  let next = -1;
  for (let f = numFrames - 1; f >= 0; f--) {
    if (Number.isFinite(track[f * 3])) next = f;
    else for (let a = 0; a < 3; a++) track[f * 3 + a] = track[next * 3 + a];
  }
  return track;
}

// Robust bounds (as robustBounds) of every present sample relative to its
// frame's point of `track` (centroidTrack): the space the body takes around
// its pelvis, for a camera that follows it.
export function relativeBounds(xyz, numMarkers, numFrames, track, maxSamples = 20000) {
  const step = Math.max(1, Math.floor((numFrames * numMarkers) / maxSamples));
  const frames = Math.ceil(numFrames / step);
  const rel = new Float64Array(frames * numMarkers * 3);
  let k = 0;
  for (let f = 0; f < numFrames; f += step) {
    for (let i = 0; i < numMarkers; i++) {
      const p = (f * numMarkers + i) * 3;
      for (let a = 0; a < 3; a++) rel[k++] = xyz[p + a] - track[f * 3 + a];
    }
  }
  return robustBounds(rel.subarray(0, k), maxSamples);
}

// A round grid spacing (metres) for a floor about `extent` metres across:
// about 8 to 20 cells.
export function gridStep(extent) {
  const steps = [0.05, 0.1, 0.25, 0.5, 1, 2, 5, 10];
  for (const s of steps) if (extent / s <= 20) return s;
  return steps[steps.length - 1];
}

const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const unit = (a) => {
  const l = Math.hypot(a[0], a[1], a[2]) || 1;
  return [a[0] / l, a[1] / l, a[2] / l];
};

// The distance from the box's centre at which a perspective camera looking
// back along `dir` (unit, from the centre towards the camera; +Y up) sees
// every corner of the box [min, max] inside its view, with `margin` of the
// half-width and half-height to spare. vfov in degrees, aspect = width /
// height. -> {center, distance}
export function fitBox(min, max, dir, { vfov = 40, aspect = 1, margin = 0.08 } = {}) {
  const center = [0, 1, 2].map((a) => (min[a] + max[a]) / 2);
  const back = unit(dir);
  const forward = back.map((v) => -v);
  let right = cross(forward, [0, 1, 0]);
  if (Math.hypot(...right) < 1e-9) right = [1, 0, 0];
  right = unit(right);
  const up = cross(right, forward);
  const tanV = Math.tan((vfov * Math.PI) / 360) / (1 + margin);
  const tanH = tanV * Math.max(1e-3, aspect);
  let distance = 0;
  for (let k = 0; k < 8; k++) {
    const c = [0, 1, 2].map((a) => ((k >> a) & 1 ? max[a] : min[a]) - center[a]);
    const depth = dot(c, back);
    distance = Math.max(distance, depth + Math.abs(dot(c, right)) / tanH, depth + Math.abs(dot(c, up)) / tanV);
  }
  return { center, distance: Math.max(distance, 1e-3) };
}
