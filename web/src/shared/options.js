// The method selector's choice + parameter fields -> the options object the
// bindings read (wasm/bindings.cpp read_options_of). Pure, tested in Vitest.
//
// The defaults are the core's (the module's defaults(), sent with the
// worker's ready reply), under the same keys as the options: the page holds
// no default of its own. A key the core gives no default for is left out,
// and the core's own default then applies.

export const METHOD_CHOICES = [
  { value: 'auto', label: 'Auto: best per gap, self-validated', method: 'auto' },
  { value: 'pca-r2', label: 'PCA, strategy R2 (Gløersen & Federolf 2016)', method: 'pca', strategy: 'r2' },
  {
    value: 'pca-r2-auto',
    label: "PCA R2 as auto runs it (ridge solve, blended borders)",
    method: 'pca',
    strategy: 'r2',
    pcaAsAuto: true,
  },
  { value: 'pca-r1', label: 'PCA, strategy R1', method: 'pca', strategy: 'r1' },
  { value: 'pca2013', label: 'PCA 2013 (Federolf), chosen neighbours', method: 'pca2013' },
  { value: 'linear', label: 'Linear interpolation', method: 'linear' },
  { value: 'spline', label: 'Cubic spline', method: 'spline' },
  { value: 'rigid', label: 'Rigid body (neighbour markers)', method: 'rigid' },
  { value: 'pattern', label: 'Pattern (a similar marker)', method: 'pattern' },
  { value: 'local', label: 'Local PCA (in a segment frame)', method: 'local' },
  { value: 'blend', label: 'Blend (mean of PCA and local PCA)', method: 'blend' },
];

export const BASES = ['reference', 'invariant'];

// Which parameter groups each choice shows ('validate': the optional
// self-validation, always on for auto).
export function parameterGroups(choice) {
  if (choice === 'pca-r2' || choice === 'pca-r2-auto') return ['pca', 'r2', 'validate'];
  if (choice === 'pca-r1') return ['pca', 'validate'];
  if (choice === 'pca2013') return ['pca2013', 'validate'];
  if (choice === 'auto') return [];
  return ['validate'];
}

// The choice that is the core's default method (and strategy), or null.
export function defaultChoice(defaults = {}) {
  const { method, strategy } = defaults || {};
  const c = METHOD_CHOICES.find(
    (m) => m.method === method && !m.pcaAsAuto && (!m.strategy || !strategy || m.strategy === strategy),
  );
  return c ? c.value : null;
}

function number(value) {
  const x = typeof value === 'number' ? value : parseFloat(value);
  return Number.isFinite(x) ? x : undefined;
}

// params: {sigmaMm, gappedWeight, distalThreshold, minCumSv, basis, near[],
// second[], nearWeight, secondWeight, numPcs, validate, maxExpectedErrorMm}
// as read from the form; `defaults`: the core's (see above). Each option is
// the form's value, else the core's default, else left out.
// maxExpectedErrorMm (auto's ceiling) is passed only when it is a positive
// number; validate (not for auto, which always validates) only when it is
// true or false (an undecided checkbox is null).
export function buildFillOptions(choice, params = {}, defaults = {}) {
  const d = defaults || {};
  const c = METHOD_CHOICES.find((m) => m.value === choice) || METHOD_CHOICES.find((m) => m.value === defaultChoice(d));
  const options = {};
  const value = (key) => number(params[key]) ?? number(d[key]);
  const set = (key, v) => {
    if (v !== undefined) options[key] = v;
  };
  if (c) options.method = c.method;
  const limit = value('maxExpectedErrorMm');
  if (limit > 0) options.maxExpectedErrorMm = limit;
  if (!c) return options;
  if (c.method !== 'auto') {
    const validate = typeof params.validate === 'boolean' ? params.validate : d.validate;
    if (typeof validate === 'boolean') options.validate = validate;
  }
  if (c.method === 'pca') {
    options.strategy = c.strategy;
    // pca as auto weighs it for a gap (core: FillOptions::pca_as_auto)
    if (c.pcaAsAuto) options.pcaAsAuto = true;
    set('sigmaMm', value('sigmaMm'));
    set('gappedWeight', value('gappedWeight'));
    set('minCumSv', value('minCumSv'));
    set('basis', BASES.includes(params.basis) ? params.basis : BASES.includes(d.basis) ? d.basis : undefined);
    if (c.strategy === 'r2') set('distalThreshold', value('distalThreshold'));
  } else if (c.method === 'pca2013') {
    options.near = [...(params.near || [])];
    options.second = [...(params.second || [])];
    set('nearWeight', value('nearWeight'));
    set('secondWeight', value('secondWeight'));
    const pcs = value('numPcs');
    if (pcs !== undefined) options.numPcs = Math.round(pcs);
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

// How a file is read: {zerosMissing: true} is the CLI's --zeros-missing (a
// TRC marker at exactly 0, 0, 0 is a gap; other formats ignore it). The
// bindings always get both keys (wasm/bindings.cpp read_options_of).
export function readOf(read) {
  return { zerosMissing: !!(read && read.zerosMissing === true) };
}

// Whether a trial (as the page got it: format, xyz, numFrames, markers)
// holds a marker at exactly 0, 0, 0 in some frame: the case for the
// "0, 0, 0 is a gap" option (TRC only).
export function hasZeroTriplets(trial) {
  if (!trial || trial.format !== 'trc' || !trial.xyz) return false;
  const xyz = trial.xyz;
  for (let i = 0; i + 2 < xyz.length; i += 3) if (xyz[i] === 0 && xyz[i + 1] === 0 && xyz[i + 2] === 0) return true;
  return false;
}
