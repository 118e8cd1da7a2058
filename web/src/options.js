// The method selector's choice + parameter fields -> the options object the
// bindings read (wasm/bindings.cpp read_options). Pure, tested in Vitest.

export const METHOD_CHOICES = [
  { value: 'auto', label: 'Auto: best per gap, self-validated (default)', method: 'auto' },
  { value: 'pca-r2', label: 'PCA, strategy R2 (Gløersen & Federolf 2016)', method: 'pca', strategy: 'r2' },
  { value: 'pca-r1', label: 'PCA, strategy R1', method: 'pca', strategy: 'r1' },
  { value: 'pca2013', label: 'PCA 2013 (Federolf), chosen neighbours', method: 'pca2013' },
  { value: 'linear', label: 'Linear interpolation', method: 'linear' },
  { value: 'spline', label: 'Cubic spline', method: 'spline' },
  { value: 'rigid', label: 'Rigid body (neighbour markers)', method: 'rigid' },
  { value: 'pattern', label: 'Pattern (a similar marker)', method: 'pattern' },
  { value: 'local', label: 'Local PCA (in a segment frame)', method: 'local' },
  { value: 'blend', label: 'Blend (mean of PCA and local PCA)', method: 'blend' },
];

// Which parameter groups each choice shows ('validate': the optional
// self-validation, always on for auto).
export function parameterGroups(choice) {
  if (choice === 'pca-r2') return ['pca', 'r2', 'validate'];
  if (choice === 'pca-r1') return ['pca', 'validate'];
  if (choice === 'pca2013') return ['pca2013', 'validate'];
  if (choice === 'auto') return [];
  return ['validate'];
}

function num(value, fallback) {
  const x = typeof value === 'number' ? value : parseFloat(value);
  return Number.isFinite(x) ? x : fallback;
}

// params: {sigmaMm, gappedWeight, distalThreshold, minCumSv, basis, near[],
// second[], nearWeight, secondWeight, numPcs, validate, maxExpectedErrorMm}
// as read from the form. maxExpectedErrorMm (auto's ceiling) is passed only
// when it is a positive number: otherwise the core's default holds.
export function buildFillOptions(choice, params = {}) {
  const c = METHOD_CHOICES.find((m) => m.value === choice) || METHOD_CHOICES[0];
  const options = { method: c.method };
  const limit = num(params.maxExpectedErrorMm, NaN);
  if (limit > 0) options.maxExpectedErrorMm = limit;
  if (c.method !== 'auto' && params.validate) options.validate = true;
  if (c.method === 'pca') {
    options.strategy = c.strategy;
    options.sigmaMm = num(params.sigmaMm, 200);
    options.gappedWeight = num(params.gappedWeight, 0.02);
    options.minCumSv = num(params.minCumSv, 0.99);
    options.basis = params.basis === 'invariant' ? 'invariant' : 'reference';
    if (c.strategy === 'r2') options.distalThreshold = num(params.distalThreshold, 0.5);
  } else if (c.method === 'pca2013') {
    options.near = [...(params.near || [])];
    options.second = [...(params.second || [])];
    options.nearWeight = num(params.nearWeight, 10);
    options.secondWeight = num(params.secondWeight, 5);
    options.numPcs = Math.round(num(params.numPcs, 40));
  }
  return options;
}

// Neighbour suggestion for pca2013: the markers nearest (mean distance over
// the frames where both are present) to `marker`; first `nearCount` go to
// "near", the next `secondCount` to "second".
export function suggestNeighbours(xyz, numMarkers, numFrames, marker, nearCount = 3, secondCount = 3) {
  const step = Math.max(1, Math.floor(numFrames / 300));
  const dist = [];
  for (let j = 0; j < numMarkers; j++) {
    if (j === marker) continue;
    let sum = 0;
    let n = 0;
    for (let f = 0; f < numFrames; f += step) {
      const a = (f * numMarkers + marker) * 3;
      const b = (f * numMarkers + j) * 3;
      if (!Number.isFinite(xyz[a]) || !Number.isFinite(xyz[b])) continue;
      sum += Math.hypot(xyz[a] - xyz[b], xyz[a + 1] - xyz[b + 1], xyz[a + 2] - xyz[b + 2]);
      n++;
    }
    if (n) dist.push([sum / n, j]);
  }
  dist.sort((p, q) => p[0] - q[0]);
  return {
    near: dist.slice(0, nearCount).map((d) => d[1]),
    second: dist.slice(nearCount, nearCount + secondCount).map((d) => d[1]),
  };
}
