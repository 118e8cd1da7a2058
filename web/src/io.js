import { expectedErrorMm, gapWarnings, heldExpectedMm } from './gap-overview.js';
import { mmPerUnit as mmPerUnitOf } from './geometry.js';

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
// own frame numbers; seconds from the rate (or the time column). Each row
// carries the chosen fill's expectation in mm (null if none), every warning
// about the gap (its own and the report's that name it), and, for a gap
// auto held back over the limit, the held method and its expectation.
export function gapRows(trial, report) {
  const rate = trial.rate > 0 ? trial.rate : 0;
  const scale = mmPerUnitOf(trial.units);
  return report.gaps.map((g) => {
    const e = expectedErrorMm(g, scale);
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
      expectedMeanMm: e ? e.mean : null,
      expectedMaxMm: e && Number.isFinite(e.max) ? e.max : null,
      warnings: gapWarnings(g, { reportWarnings: report.warnings, markerName: trial.markers[g.marker] }),
      overLimit: !!g.overLimit,
      heldMethod: g.heldMethod || null,
      heldExpectedMm: g.overLimit ? heldExpectedMm(g) : null,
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
    gaps: gapRows(trial, result.report).map((r, i) => {
      const { markerIndex, filled, expectedError, expectedMeanMm, expectedMaxMm, warnings, overLimit, ...rest } = r;
      const { heldMethod, heldExpectedMm: heldMm, ...row } = rest;
      const g = result.report.gaps[i];
      const out = { ...row };
      if (expectedError != null) out.expectedError = round(expectedError, 4);
      if (expectedMeanMm != null) out.expectedMeanMm = round(expectedMeanMm, 4);
      if (expectedMaxMm != null) out.expectedMaxMm = round(expectedMaxMm, 4);
      if (warnings.length) out.warnings = warnings;
      if (overLimit) {
        out.overLimit = true;
        out.heldMethod = heldMethod;
        if (heldMm != null) out.heldExpectedMm = round(heldMm, 4);
      }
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

// A File's bytes. A large one is read as a stream into one buffer, chunk
// by chunk: file.arrayBuffer() hands a 170 MB file over in a few tasks of
// half a second each on the page's thread.
export async function readFileBytes(file, { streamAbove = 8 * 1024 * 1024 } = {}) {
  if (!(file.size > streamAbove) || typeof file.stream !== 'function') {
    return new Uint8Array(await file.arrayBuffer());
  }
  const out = new Uint8Array(file.size);
  const reader = file.stream().getReader();
  let offset = 0;
  let sinceYield = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    if (offset + value.length > out.length) throw new Error('the file grew while it was read');
    out.set(value, offset);
    offset += value.length;
    // Chunks already queued resolve as microtasks, all in one task: let the
    // page's thread go every few MB.
    sinceYield += value.length;
    if (sinceYield >= 4 * 1024 * 1024) {
      sinceYield = 0;
      await new Promise((resolve) => setTimeout(resolve, 0));
    }
  }
  return offset === out.length ? out : out.subarray(0, offset);
}

// A dropped folder's files (FileSystemEntry, from webkitGetAsEntry), walked
// depth first: [{file, path}] with the path inside the drop ('walk/t1.trc'),
// sorted by path. `keep(name)` picks which of a folder's files count; files
// dropped by themselves are always kept.
export async function filesFromEntries(entries, keep = () => true) {
  const out = [];
  const fileOf = (entry) => new Promise((resolve, reject) => entry.file(resolve, reject));
  const readAll = async (dir) => {
    // readEntries returns at most ~100 entries per call: read until empty.
    const reader = dir.createReader();
    const all = [];
    for (;;) {
      const batch = await new Promise((resolve, reject) => reader.readEntries(resolve, reject));
      if (!batch.length) return all;
      all.push(...batch);
    }
  };
  const walk = async (entry, inFolder) => {
    if (!entry) return;
    const path = String(entry.fullPath || entry.name).replace(/^\/+/, '');
    if (entry.isDirectory) {
      for (const child of await readAll(entry)) await walk(child, true);
    } else if (entry.isFile && (!inFolder || keep(entry.name))) {
      out.push({ file: await fileOf(entry), path });
    }
  };
  for (const entry of entries) await walk(entry, false);
  return out.sort((a, b) => (a.path < b.path ? -1 : a.path > b.path ? 1 : 0));
}

// Drag-and-drop anywhere on the page. `onFile(file)` for one dropped file;
// `onHover(bool)`. With `onFiles`, several files or a folder go to
// onFiles(promise of [{file, path}]) instead (`keep` filters a folder's files).
export function installDropTarget(target, onFile, onHover = () => {}, { onFiles, keep } = {}) {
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
    const files = Array.from(e.dataTransfer.files);
    if (onFiles) {
      // The entries must be taken during the event: the list empties after it.
      const items = Array.from(e.dataTransfer.items || []).filter((i) => i.kind === 'file');
      const entries = items.map((i) => (i.webkitGetAsEntry ? i.webkitGetAsEntry() : null));
      const folder = entries.some((en) => en && en.isDirectory);
      if (folder && entries.every(Boolean)) {
        onFiles(filesFromEntries(entries, keep));
        return;
      }
      if (files.length > 1) {
        onFiles(Promise.resolve(files.map((file) => ({ file, path: file.name }))));
        return;
      }
    }
    if (files[0]) onFile(files[0]);
  });
}
