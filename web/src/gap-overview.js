// One row per marker across the trial's duration, its gaps drawn as marks
// (red before a fill). After a fill each mark takes the colour of its
// expected error (the chosen fill's expectation in mm from the report):
// green under 2 mm, amber under 10 mm, red from 10 mm, over the limit or not
// filled, purple when auto held its fill back because the expectation is
// over the limit, grey when filled without validation. A gap with a warning
// is at most amber, never green. Clicking a row (or Enter on it) selects
// that marker.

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
function reportWarningsFor(gap, reportWarnings, markerName) {
  if (markerName == null) return [];
  const prefix = `${markerName} frames ${gap.start}-${gap.end}: `;
  return (reportWarnings || []).filter((w) => String(w).startsWith(prefix)).map((w) => String(w).slice(prefix.length));
}

// Every warning about a gap: its own (gapWarnings) and the report's that
// name it, each once (a report warning that only repeats a gap warning,
// e.g. with "; check this gap" added, is kept in its longer form).
export function gapWarnings(gap, { reportWarnings = [], markerName = null } = {}) {
  const own = (gap.gapWarnings || []).map(String);
  const named = reportWarningsFor(gap, reportWarnings, markerName);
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
export function classifyGap(gap, mmPerUnit = 1, { reportWarnings = [], markerName = null, limitMm = null } = {}) {
  const warnings = gapWarnings(gap, { reportWarnings, markerName });
  const withWarnings = (text) => (warnings.length ? `${text} · warning: ${warnings.join(' · warning: ')}` : text);
  if (!gap.filled) {
    const key = gap.overLimit ? 'held' : 'poor';
    const mm = gap.overLimit ? heldExpectedMm(gap) : null;
    const text = `${gap.overLimit ? 'held: over the limit, ' : ''}not filled: ${reasonText(gap.reason)}`;
    return { key, mm, text: withWarnings(text), warnings };
  }
  const e = expectedErrorMm(gap, mmPerUnit);
  if (!e) return { key: 'none', mm: null, text: withWarnings(`filled by ${gap.method}, not validated`), warnings };
  let key = ERROR_CLASSES.find((c) => e.mean < c.below)?.key || 'poor';
  if (Number.isFinite(limitMm) && e.mean > limitMm) key = 'poor';
  if (warnings.length && key === 'good') key = 'fair';
  const n = e.score ? e.score.simulated : 0;
  const len = e.score ? e.score.length : 0;
  const max = Number.isFinite(e.max) ? `max ${e.max.toFixed(2)} mm; ` : '';
  const basis = e.score ? `(${max}${n} simulated gap${n === 1 ? '' : 's'} of ${len} frame${len === 1 ? '' : 's'})` : '';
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

export class GapOverview {
  constructor(container, { onSelect } = {}) {
    this.container = container;
    this.onSelect = onSelect || (() => {});
    this.rows = [];
    this.marks = new Map();
    container.addEventListener('click', (e) => {
      const row = e.target.closest('[data-marker]');
      if (row) this.onSelect(Number(row.dataset.marker));
    });
    container.addEventListener('keydown', (e) => {
      const row = e.target.closest('[data-marker]');
      if (!row) return;
      if (e.key === 'Enter') {
        e.preventDefault();
        e.stopPropagation();
        this.onSelect(Number(row.dataset.marker));
      }
    });
  }

  // gaps: [{marker, start, end}] (0-based, inclusive frames)
  setTrial(markers, numFrames, gaps) {
    this.container.replaceChildren();
    this.rows = [];
    this.marks = new Map();
    this.numFrames = numFrames;
    this.markerNames = markers;
    const byMarker = markers.map(() => []);
    gaps.forEach((g, index) => byMarker[g.marker].push({ ...g, index }));
    const fragment = document.createDocumentFragment();
    markers.forEach((name, i) => {
      const row = document.createElement('div');
      row.className = 'gap-row';
      row.dataset.marker = String(i);
      row.tabIndex = 0;
      row.setAttribute('role', 'option');
      row.setAttribute('aria-selected', 'false');
      const label = document.createElement('span');
      label.className = 'gap-name';
      label.textContent = String(name).split(':').pop(); // 'Subject:LASI' -> 'LASI'
      label.title = name;
      const track = document.createElement('span');
      track.className = 'gap-track';
      for (const g of byMarker[i]) {
        const mark = document.createElement('i');
        mark.className = 'gap-mark';
        mark.style.left = `${(100 * g.start) / numFrames}%`;
        mark.style.width = `max(2px, ${(100 * (g.end - g.start + 1)) / numFrames}%)`;
        mark.title = `${name}: frames ${g.start + 1}–${g.end + 1}`;
        mark.dataset.title = mark.title;
        track.appendChild(mark);
        this.marks.set(`${g.marker}:${g.start}`, mark);
      }
      const count = document.createElement('span');
      count.className = 'gap-count';
      count.textContent = byMarker[i].length ? String(byMarker[i].length) : '';
      row.append(label, track, count);
      fragment.appendChild(row);
      this.rows.push(row);
    });
    this.container.appendChild(fragment);
  }

  // After a fill: colour each reported gap by its expected error (see
  // classifyGap); `mmPerUnit` converts the report's file units.
  // `reportWarnings`, `markers` (names) and `limitMm` as classifyGap takes them.
  setStatus(reportGaps, { mmPerUnit = 1, reportWarnings = [], markers = this.markerNames || [], limitMm = null } = {}) {
    const counts = Object.fromEntries(ERROR_CLASSES.map((c) => [c.key, 0]));
    for (const g of reportGaps) {
      const mark = this.marks.get(`${g.marker}:${g.start}`);
      if (!mark) continue;
      const c = classifyGap(g, mmPerUnit, { reportWarnings, markerName: markers[g.marker], limitMm });
      counts[c.key]++;
      mark.classList.toggle('filled', !!g.filled);
      mark.classList.toggle('unfilled', !g.filled);
      for (const k of ERROR_CLASSES) mark.classList.toggle(`err-${k.key}`, k.key === c.key);
      mark.dataset.error = c.key;
      if (c.mm != null) mark.dataset.errorMm = String(c.mm);
      else delete mark.dataset.errorMm;
      mark.title = `${mark.dataset.title} · ${c.text}`;
      mark.classList.toggle('warned', c.warnings.length > 0);
      mark.dataset.warnings = String(c.warnings.length);
    }
    return counts;
  }

  setSelected(marker) {
    this.rows.forEach((row, i) => {
      const on = i === marker;
      row.classList.toggle('selected', on);
      row.setAttribute('aria-selected', on ? 'true' : 'false');
    });
    // Scroll only the list itself (scrollIntoView would scroll the page too).
    const row = this.rows[marker];
    const box = this.container;
    if (row && box.clientHeight) {
      const top = row.offsetTop; // .gap-overview is position: relative
      if (top < box.scrollTop) box.scrollTop = top;
      else if (top + row.offsetHeight > box.scrollTop + box.clientHeight)
        box.scrollTop = top + row.offsetHeight - box.clientHeight;
    }
  }
}

// The colour key under the overview: one swatch per class, with how many
// gaps fall in it (`counts` from setStatus); empty `counts` hides it.
export function renderErrorLegend(container, counts) {
  if (!counts) {
    container.hidden = true;
    container.replaceChildren();
    return;
  }
  container.replaceChildren(
    ...ERROR_CLASSES.map((c) => {
      const item = document.createElement('span');
      item.className = 'legend-item';
      item.dataset.error = c.key;
      const swatch = document.createElement('i');
      swatch.className = `gap-swatch err-${c.key}`;
      item.append(swatch, `${c.label} (${counts[c.key] || 0})`);
      return item;
    }),
  );
  container.title = 'Expected error of each gap: the mean error of its method on simulated gaps like it';
  container.hidden = false;
}
