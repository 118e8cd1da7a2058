// File in, files out: drop anywhere / picker, downloads via Blob URLs that
// are revoked once the download has started, and the JSON fill report.

// `<name>_filled.<ext>`: the input's base name, the output format's extension.
export function filledName(inputName, extension) {
  const base = String(inputName || 'trial').replace(/\.[^./\\]*$/, '') || 'trial';
  return `${base}_filled.${extension}`;
}

export function reportName(inputName) {
  const base = String(inputName || 'trial').replace(/\.[^./\\]*$/, '') || 'trial';
  return `${base}_filled_report.json`;
}

function round(x, digits = 4) {
  const k = 10 ** digits;
  return Math.round(x * k) / k;
}

// The core's reason may already start with "not filled:".
function reasonText(reason) {
  const r = String(reason || '')
    .replace(/^\s*not filled:\s*/i, '')
    .trim();
  return r || 'unknown reason';
}

// Self-validation's mean error for the method that filled the gap (file
// units), or null when the gap was not validated.
function expectedError(gap) {
  const score = (gap.expected || []).find((e) => e.method === gap.method && e.simulated > 0);
  return score ? score.meanError : null;
}

// One row per gap for the table and the JSON report. Frames are the file's
// own frame numbers; seconds from the rate (or the time column).
export function gapRows(trial, report) {
  const rate = trial.rate > 0 ? trial.rate : 0;
  return report.gaps.map((g) => {
    const first = trial.frameNumbers[g.start] ?? g.start + 1;
    const last = trial.frameNumbers[g.end] ?? g.end + 1;
    const frames = g.end - g.start + 1;
    return {
      marker: trial.markers[g.marker],
      markerIndex: g.marker,
      firstFrame: first,
      lastFrame: last,
      frames,
      seconds: rate ? round(frames / rate) : null,
      method: g.method,
      status: g.filled ? 'filled' : `not filled: ${reasonText(g.reason)}`,
      filled: !!g.filled,
      expectedError: expectedError(g),
    };
  });
}

export function buildReport({ fileName, outputName, trial, result, options, fillMs }) {
  return {
    tool: 'gapless',
    file: fileName,
    output: outputName,
    markers: trial.markers.length,
    frames: trial.numFrames,
    rate: trial.rate,
    units: trial.units,
    options,
    fillMs: round(fillMs, 1),
    filled: result.report.filledCount,
    notFilled: result.report.unfilledCount,
    warnings: result.report.warnings,
    gaps: gapRows(trial, result.report).map(({ markerIndex, filled, expectedError, ...row }, i) => {
      const g = result.report.gaps[i];
      const out = { ...row };
      if (expectedError != null) out.expectedError = round(expectedError, 4);
      if (g.expected && g.expected.length) out.validation = g.expected;
      if (Number.isFinite(g.jumpStart)) out.jumpStart = round(g.jumpStart, 3);
      if (Number.isFinite(g.jumpEnd)) out.jumpEnd = round(g.jumpEnd, 3);
      return out;
    }),
  };
}

// Starts a download of `data` named `name`; the Blob URL is revoked after
// the click has handed the blob to the download manager.
export function downloadBlob(data, name, type, doc = globalThis.document) {
  const blob = data instanceof Blob ? data : new Blob([data], { type });
  const url = URL.createObjectURL(blob);
  const a = doc.createElement('a');
  a.href = url;
  a.download = name;
  a.rel = 'noopener';
  a.style.display = 'none';
  doc.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
  return url;
}

// Drag-and-drop anywhere on the page. `onFile(file)`; `onHover(bool)`.
export function installDropTarget(target, onFile, onHover = () => {}) {
  let depth = 0;
  const hasFiles = (e) => Array.from(e.dataTransfer?.types || []).includes('Files');
  target.addEventListener('dragenter', (e) => {
    if (!hasFiles(e)) return;
    e.preventDefault();
    depth++;
    onHover(true);
  });
  target.addEventListener('dragover', (e) => {
    if (!hasFiles(e)) return;
    e.preventDefault();
    e.dataTransfer.dropEffect = 'copy';
  });
  target.addEventListener('dragleave', () => {
    depth = Math.max(0, depth - 1);
    if (!depth) onHover(false);
  });
  target.addEventListener('drop', (e) => {
    if (!hasFiles(e)) return;
    e.preventDefault();
    depth = 0;
    onHover(false);
    const file = e.dataTransfer.files[0];
    if (file) onFile(file);
  });
}
