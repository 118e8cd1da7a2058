// A fill report's gaps, read for the page: the expected error of each fill
// in mm, its warnings, its class (the colour the overview and the gap table
// give it), and one row per gap. The report that is downloaded is the
// core's own (reportJson); nothing here writes one. Pure functions, tested
// in Vitest.
//
// The classes: green under 2 mm, amber under 10 mm, red from 10 mm, over the
// limit or not filled, purple when auto held its fill back because the
// expectation is over the limit, grey when filled without validation. A gap
// with a warning is at most amber, never green.
import { mmPerUnit as mmPerUnitOf } from './geometry.js';

// Upper bounds (mm, exclusive) of the good and fair classes.
export const ERROR_CLASSES = [
  { key: 'good', label: '< 2 mm', below: 2 },
  { key: 'fair', label: '2–10 mm or a warning', below: 10 },
  { key: 'poor', label: '≥ 10 mm or not filled', below: Infinity },
  { key: 'held', label: 'held: over the limit' },
  { key: 'none', label: 'filled, not validated' },
];

// A reported gap's expected error in mm: the report's expectation of the
// chosen fill (expectedMeanMm / expectedMaxMm, mm whatever the file's units)
// with the candidate's score (simulated gaps, length); null when the fill
// has no expectation. Reports without expectedMeanMm fall back to the
// method's score in file units (× mmPerUnit).
export function expectedErrorMm(gap, mmPerUnit = 1) {
  const score = (gap.expected || []).find(
    (e) => e.method === gap.method && e.simulated > 0 && Number.isFinite(e.meanError),
  );
  if (gap.expectedMeanMm !== undefined) {
    if (!Number.isFinite(gap.expectedMeanMm)) return null;
    const max = Number.isFinite(gap.expectedMaxMm) ? gap.expectedMaxMm : NaN;
    return { mean: gap.expectedMeanMm, max, score: score || null };
  }
  return score ? { mean: score.meanError * mmPerUnit, max: score.maxError * mmPerUnit, score } : null;
}

// The report-level warnings that name a gap ("<marker> frames <start>-<end>:
// ...", 0-based frames, as the core writes them), their text after the name.
// The report names a gap by the file's frame numbers (`frames`: [first,
// last]; by default start + 1 and end + 1, the core's numbering when the file
// has none), never by the 0-based start and end.
function reportWarningsFor(gap, reportWarnings, markerName, frames) {
  if (markerName == null) return [];
  const [first, last] = frames || [gap.start + 1, gap.end + 1];
  const prefix = `${markerName} frames ${first}-${last}: `;
  return (reportWarnings || []).filter((w) => String(w).startsWith(prefix)).map((w) => String(w).slice(prefix.length));
}

// The report-level warnings that name no gap: about the whole trial or the
// whole fill ("no marker is measured in every frame: ..."), which the gap
// table cannot show. `markerNames`: the trial's.
export function trialWarnings(reportWarnings, markerNames = []) {
  const names = markerNames.map(String);
  const namesAGap = (w) => names.some((n) => w.startsWith(`${n} frames `) && /^\d+-\d+: /.test(w.slice(n.length + 8)));
  return (reportWarnings || []).map(String).filter((w) => !namesAGap(w));
}

// Every warning about a gap: its own (gapWarnings) and the report's that
// name it, each once (a report warning that only repeats a gap warning,
// e.g. with "; check this gap" added, is kept in its longer form).
export function gapWarnings(gap, { reportWarnings = [], markerName = null, frames = null } = {}) {
  const own = (gap.gapWarnings || []).map(String);
  const named = reportWarningsFor(gap, reportWarnings, markerName, frames);
  const out = own.filter((w) => !named.some((n) => n !== w && n.startsWith(w)));
  for (const n of named) if (!out.includes(n)) out.push(n);
  return out;
}

// The reason of an unfilled gap without its "not filled:" prefix.
export function reasonText(reason) {
  return (
    String(reason || '')
      .replace(/^\s*not filled:\s*/i, '')
      .trim() || 'unknown reason'
  );
}

// -> {key: 'good'|'fair'|'poor'|'held'|'none', mm (or null), text (for the
// tooltip), warnings}. `reportWarnings` and `markerName` attach the report's
// warnings that name this gap; `limitMm` (the fill's maxExpectedErrorMm):
// a filled gap expected over it is red.
// The core's warning on a held gap the user accepted: over its limit, or
// held at any estimate (no simulated gap vouched for it).
const ACCEPTED_HELD = /^accepted (over the limit|although held)/;

export function classifyGap(
  gap,
  mmPerUnit = 1,
  { reportWarnings = [], markerName = null, frames = null, limitMm = null } = {},
) {
  const warnings = gapWarnings(gap, { reportWarnings, markerName, frames });
  const withWarnings = (text) => (warnings.length ? `${text} · warning: ${warnings.join(' · warning: ')}` : text);
  if (!gap.filled) {
    const key = gap.overLimit ? 'held' : 'poor';
    const mm = gap.overLimit ? heldExpectedMm(gap) : null;
    // held at any estimate (heldLimitMm 0): no simulated gap vouches for it
    const held = gap.heldLimitMm === 0 ? 'held for review, ' : 'held: over the limit, ';
    const text = `${gap.overLimit ? held : ''}not filled: ${reasonText(gap.reason)}`;
    return { key, mm, text: withWarnings(text), warnings };
  }
  const e = expectedErrorMm(gap, mmPerUnit);
  if (!e) return { key: 'none', mm: null, text: withWarnings(`filled by ${gap.method}, not validated`), warnings };
  let key = ERROR_CLASSES.find((c) => e.mean < c.below)?.key || 'poor';
  if (Number.isFinite(limitMm) && e.mean > limitMm) key = 'poor';
  // accepted by the user over the limit it was held to (the fill's, half of
  // it for a fill with a warning, or none): poor, whatever the number
  if (warnings.some((w) => ACCEPTED_HELD.test(w))) key = 'poor';
  if (warnings.length && key === 'good') key = 'fair';
  const n = e.score ? e.score.simulated : 0;
  const len = e.score ? e.score.length : 0;
  const max = Number.isFinite(e.max) ? `max ${e.max.toFixed(2)} mm; ` : '';
  // The core scales an estimate up where the gap moves harder than its
  // simulated gaps (the report's `harder`); the basis says by how much.
  const harder = e.score && e.score.harder >= 1.05 ? `, scaled ×${e.score.harder.toFixed(1)} for harder motion` : '';
  // An edge gap with room for one simulated gap of its length also rests on
  // shorter ones (the core's second opinion).
  const k = e.score && e.score.shorterSimulated > 0 ? e.score.shorterSimulated : 0;
  const shorter = k ? ` and ${k} shorter (up to ${e.score.shorterLength})` : '';
  const basis = e.score
    ? `(${max}${n} simulated gap${n === 1 ? '' : 's'} of ${len} frame${len === 1 ? '' : 's'}${shorter}${harder})`
    : '';
  return {
    key,
    mm: e.mean,
    text: withWarnings(`filled by ${gap.method}, expected error ${e.mean.toFixed(2)} mm ${basis}`.trim()),
    warnings,
  };
}

// The expectation (mm) of the fill auto held back: the report's (the core
// gives a held gap the expectation that was over the limit), else its
// candidate's score.
export function heldExpectedMm(gap) {
  if (Number.isFinite(gap.expectedMeanMm)) return gap.expectedMeanMm;
  const e = (gap.expected || []).find((c) => c.method === gap.heldMethod && Number.isFinite(c.meanErrorMm));
  return e ? e.meanErrorMm : null;
}

export function round(x, digits = 4) {
  const k = 10 ** digits;
  return Math.round(x * k) / k;
}

// An expected error as the page shows it: always in mm, with the unit
// ("0.27 mm"), whatever the file's units; '—' when there is none.
export function formatMm(x) {
  return typeof x === 'number' && Number.isFinite(x) ? `${x.toFixed(2)} mm` : '—';
}

// Frame index `f` (0-based) as the file numbers it: its frame number when
// the trial has one per frame, else f + 1 (as the core's report writes
// first_frame and last_frame).
export function fileFrame(frameNumbers, numFrames, f) {
  const n = frameNumbers && frameNumbers.length === numFrames ? frameNumbers[f] : NaN;
  return Number.isFinite(n) ? n : f + 1;
}

// A gap auto wrote because the fill was told to accept it over the limit
// (the core says so in a warning).
export const acceptedOverLimit = (g) => !!g.filled && (g.gapWarnings || []).some((w) => ACCEPTED_HELD.test(w));

// The outcome of a gap, for the page's hooks (data-status): 'filled',
// 'not-filled', or what a decision made of it: 'accepted' (a fill auto held
// back, written because the user accepted it), 'rejected', 'no-data'.
export function gapStatus(gap) {
  if (gap.decision === 'rejected') return 'rejected';
  if (gap.decision === 'no-data') return 'no-data';
  if (gap.decision === 'accepted' || acceptedOverLimit(gap)) return 'accepted';
  return gap.filled ? 'filled' : 'not-filled';
}

// The quality of a gap's fill (data-quality), from its class (classifyGap):
// 'good', 'fair', 'poor', or 'unfilled'. A fill with a warning is never
// good (classifyGap sees to it), one expected over the limit is poor; one
// without an expectation (not validated) is 'fair': not known to be good,
// nor poor.
export function gapQuality(gap, key) {
  if (!gap.filled) return 'unfilled';
  if (key === 'poor' || gap.overLimit) return 'poor';
  return key === 'good' ? 'good' : 'fair';
}

// One row per gap for the gap table. Frames are the file's own frame
// numbers (the core report's first_frame and last_frame when `coreReport`,
// the parsed reportJson, is given; else the trial's frameNumbers); seconds
// from the rate. Each row carries the chosen fill's expectation in mm
// (unrounded; null if none), every warning about the gap (its own and the
// report's that name it), for a gap auto held back over the limit, the
// held method and its expectation, and the user's reason for a review
// decision on it (the core report's decision_why of a gap decided_by the
// user; '' for none).
export function gapRows(trial, report, coreReport = null) {
  const rate = trial.rate > 0 ? trial.rate : 0;
  const scale = mmPerUnitOf(trial.units);
  const core = coreReport && Array.isArray(coreReport.gaps) ? coreReport.gaps : [];
  return report.gaps.map((g, i) => {
    const c = core[i] && core[i].start === g.start && core[i].end === g.end ? core[i] : null;
    const e = expectedErrorMm(g, scale);
    const frames = g.end - g.start + 1;
    const firstFrame = c ? c.first_frame : fileFrame(trial.frameNumbers, trial.numFrames, g.start);
    const lastFrame = c ? c.last_frame : fileFrame(trial.frameNumbers, trial.numFrames, g.end);
    return {
      marker: trial.markers[g.marker],
      markerIndex: g.marker,
      start: g.start,
      end: g.end,
      firstFrame,
      lastFrame,
      frames,
      seconds: rate ? round(frames / rate) : null,
      method: g.method,
      status: g.filled ? 'filled' : `not filled: ${reasonText(g.reason)}`,
      state: gapStatus(g),
      filled: !!g.filled,
      expectedMeanMm: e ? e.mean : null,
      expectedMaxMm: e && Number.isFinite(e.max) ? e.max : null,
      warnings: gapWarnings(g, {
        reportWarnings: report.warnings,
        markerName: trial.markers[g.marker],
        frames: [firstFrame, lastFrame],
      }),
      overLimit: !!g.overLimit,
      heldMethod: g.heldMethod || null,
      heldExpectedMm: g.overLimit ? heldExpectedMm(g) : null,
      // the limit it was held to (or accepted over): the fill's, or half of it
      // for a fill with a warning (the core's reason says which)
      heldLimitMm: Number.isFinite(g.heldLimitMm) ? g.heldLimitMm : null,
      // the user's reason only: auto's own decision_why says why it chose
      why: c && c.decided_by === 'user' && typeof c.decision_why === 'string' ? c.decision_why : '',
    };
  });
}
