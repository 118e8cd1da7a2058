// After a self-validated fill (issue 5, page parts): each gap in the overview
// takes the colour of its expected error, with a legend and a tooltip giving
// the number, and the expected error against gap length is plotted per method
// (the paper's Figure 7 for the user's trial). Chromium against dist/.
import { join } from 'node:path';
import { describe, expect } from 'vitest';
import { CSV_TRIAL } from '../../scripts/web/data.mjs';
import { waitForCoverage } from './browser.js';
import { fill, openFile, openPage, recordings, serveDist } from './setup.js';

const { data, withData } = recordings('e2e validation');
const server = serveDist();

const COLOURS = {
  good: 'rgb(62, 207, 142)',
  fair: 'rgb(242, 178, 51)',
  poor: 'rgb(255, 96, 96)',
  none: 'rgb(125, 135, 148)',
  held: 'rgb(176, 124, 240)',
};

// Every gap mark: its class, the mm in its data, its tooltip, its colour.
const marks = (page) =>
  page.$$eval('.gap-mark', (els) =>
    els.map((el) => ({
      error: el.dataset.error,
      mm: el.dataset.errorMm == null ? null : Number(el.dataset.errorMm),
      title: el.title,
      warnings: Number(el.dataset.warnings || 0),
      colour: getComputedStyle(el).backgroundColor,
    })),
  );

// Each table row against its overview mark: '—' in the table is a grey
// (not validated) mark, otherwise the mark's mm rounds to the table's value.
// -> the number of rows that agree.
async function tableAgrees(page) {
  const rows = await page.$$eval('[data-testid=gap-table] tbody tr', (trs) =>
    trs.map((tr) => ({ marker: tr.dataset.marker, start: tr.dataset.start, err: tr.cells[7].textContent })),
  );
  const byKey = new Map(
    await page.$$eval('.gap-row', (els) =>
      els.flatMap((row) =>
        Array.from(row.querySelectorAll('.gap-mark'), (el) => [
          `${row.dataset.marker}:${el.dataset.start}`,
          { error: el.dataset.error, mm: el.dataset.errorMm },
        ]),
      ),
    ),
  );
  let agree = 0;
  for (const r of rows) {
    const m = byKey.get(`${r.marker}:${r.start}`);
    if (r.err === '—' ? m.error === 'none' : `${Number(m.mm).toFixed(2)} mm` === r.err) agree++;
  }
  return agree;
}

describe('self-validation on the page', () => {
  withData(
    'auto on a Vicon CSV: coloured gaps with legend and tooltips, and error against gap length per method',
    async () => {
      const b = await openPage(server.url);
      try {
        const origin = server.origin;
        const opened = await openFile(b.page, join(data, CSV_TRIAL));
        expect(opened).toMatch(/^Opened markers\.csv: 34 gaps/);
        expect(await b.page.isHidden('#error-plot-panel')).toBe(true);
        expect(await b.page.isHidden('[data-testid=gap-legend]')).toBe(true);
        // before a fill every gap is red and carries no error
        expect((await marks(b.page)).every((m) => m.error === undefined && m.colour === COLOURS.poor)).toBe(true);

        expect(await fill(b.page, 'auto')).toMatch(/34 of 34 gaps filled$/);

        // the overview: one class per gap, its colour, its number in the tooltip
        const after = await marks(b.page);
        expect(after.length).toBe(34);
        for (const m of after) {
          expect(['good', 'fair', 'poor']).toContain(m.error);
          expect(m.colour).toBe(COLOURS[m.error]);
          expect(m.mm).toBeGreaterThanOrEqual(0);
          // a gap with a warning is never green (issue 12)
          const byError = m.mm < 2 ? 'good' : m.mm < 10 ? 'fair' : 'poor';
          expect(m.error).toBe(m.warnings && byError === 'good' ? 'fair' : byError);
          expect(m.title).toMatch(
            /: frames \d+–\d+ · filled by \w+, expected error \d+\.\d\d mm \(max \d+\.\d\d mm; \d+ simulated gaps? of \d+ frames?(, scaled ×\d+\.\d for harder motion)?\)( · warning: .+)*$/,
          );
          expect(m.title).toContain(`expected error ${m.mm.toFixed(2)} mm`);
        }
        expect(after.some((m) => m.error === 'good')).toBe(true);
        // the same numbers as the table's expected-error column (this file is in mm)
        expect(await tableAgrees(b.page)).toBe(34);

        // the legend: five classes whose counts add up to the gaps
        expect(await b.page.isVisible('[data-testid=gap-legend]')).toBe(true);
        const legend = await b.page.$$eval('[data-testid=gap-legend] .legend-item', (items) =>
          items.map((i) => [i.dataset.error, Number(i.textContent.match(/\((\d+)\)$/)[1])]),
        );
        expect(legend.map(([k]) => k)).toEqual(['good', 'fair', 'poor', 'held', 'none']);
        expect(legend.reduce((s, [, n]) => s + n, 0)).toBe(34);
        for (const [k, n] of legend) expect(n).toBe(after.filter((m) => m.error === k).length);

        // the plot: at least 2 methods with points, drawn
        expect(await b.page.isVisible('[data-testid=error-plot]')).toBe(true);
        const plot = await b.page.$eval('[data-testid=error-plot]', (el) => ({
          series: Number(el.dataset.series),
          points: Number(el.dataset.points),
          labels: Array.from(el.querySelectorAll('.u-legend .u-series .u-label'), (l) => l.textContent),
        }));
        expect(plot.series).toBeGreaterThanOrEqual(2);
        expect(plot.points).toBeGreaterThanOrEqual(2 * plot.series);
        expect(plot.labels).toContain('pca');
        expect(plot.labels).toContain('spline');
        const drawn = await waitForCoverage(b.page, 300, '[data-testid=error-plot] canvas');
        expect(drawn.width).toBeGreaterThan(200);
        expect(drawn.differ).toBeGreaterThan(300);

        // a fill without validation: grey gaps, no plot
        expect(await fill(b.page, 'pca-r2', { validate: false })).toMatch(/34 of 34 gaps filled$/);
        expect((await marks(b.page)).every((m) => m.error === 'none' && m.colour === COLOURS.none)).toBe(true);
        expect(await b.page.isHidden('#error-plot-panel')).toBe(true);
        // with "Self-validate" checked, it comes back
        expect(await fill(b.page, 'pca-r2', { validate: true })).toMatch(/34 of 34 gaps filled$/);
        expect(await b.page.isVisible('[data-testid=error-plot]')).toBe(true);
        expect(await tableAgrees(b.page)).toBe(34);
        const validated = (await marks(b.page)).filter((m) => m.error !== 'none');
        expect(validated.length).toBeGreaterThan(0);
        expect(validated.every((m) => /filled by pca, expected error/.test(m.title))).toBe(true);

        expect(
          b.requests.filter((u) => !u.startsWith('data:') && !u.startsWith('blob:') && new URL(u).origin !== origin),
        ).toEqual([]);
        expect(b.errors).toEqual([]);
      } finally {
        await b.close();
      }
    },
  );
});
