// The legend of the other candidates' fills of the gap under review: one
// item per alternative, in the colour its faint chart line and its ghost
// marker are drawn in, with its method and expected mean error in mm.
//
// Hooks: the box is data-testid="alternatives" (data-for-gap: the gap's index
// in the report, data-count); each item data-testid="alt-legend" with
// data-method and data-expected-mm (mm, unrounded; left out when the
// candidate has no expectation) and data-expected-max-mm.
import { formatMm } from '../shared/gaps.js';

// `gap`: the index in the report of the gap under review, or null; `alts`:
// its alternativesOf(); `fill`: that report gap (its fill, when it has one,
// is named first: the orange line and marker).
export function renderAlternativesLegend(el, gap, alts, fill = null) {
  if (!el) return;
  const shown = gap != null && alts.length > 0;
  el.hidden = !shown;
  el.dataset.count = String(shown ? alts.length : 0);
  if (shown) el.dataset.forGap = String(gap);
  else delete el.dataset.forGap;
  if (!shown) {
    el.replaceChildren();
    return;
  }
  const title = document.createElement('span');
  title.className = 'alt-title';
  title.textContent =
    fill && fill.filled
      ? `the fill: ${fill.method} ${formatMm(fill.expectedMeanMm)}; other candidates (faint):`
      : 'not filled; the candidates (faint):';
  el.replaceChildren(
    title,
    ...alts.map((a) => {
      const item = document.createElement('span');
      item.className = 'alt-item';
      item.setAttribute('data-testid', 'alt-legend');
      item.dataset.method = a.method;
      if (a.expectedMeanMm != null) item.dataset.expectedMm = String(a.expectedMeanMm);
      if (a.expectedMaxMm != null) item.dataset.expectedMaxMm = String(a.expectedMaxMm);
      const swatch = document.createElement('span');
      swatch.className = 'alt-swatch';
      swatch.style.borderColor = a.color;
      item.append(swatch, `${a.method} ${formatMm(a.expectedMeanMm)}`);
      item.title = `${a.method}: expected mean error ${formatMm(a.expectedMeanMm)}${
        a.expectedMaxMm != null ? `, max ${formatMm(a.expectedMaxMm)}` : ''
      } (self-validation)`;
      return item;
    }),
  );
}
