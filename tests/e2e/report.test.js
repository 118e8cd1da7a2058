// What the page says of a fill, in the file's own terms and in the core's:
// frames as the file numbers them (0-based indices only in data
// attributes), expected errors in mm whatever the file's units (a file in
// metres), the gap rows' hooks, the downloaded JSON report (the core's, with
// its keys), a review's outcome on the rows and in the report, and the batch
// table's expected error in mm. Chromium against dist/, synthetic trials.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { afterRequest, batchRequest, waitForBatch } from './browser.js';
import { fill, moduleEngine, openFile, openPage, serveDist, watchPage } from './setup.js';
import { dropFiles, metresTrc } from './synthetic.js';

const server = serveDist();

// M3 missing at frame indices 150–179, which the file numbers 1151–1180.
const TRIAL = metresTrc();

// A digit, a space and "m" alone: a length in metres.
const METRES = /\d m\b/;

const gapRows = (page) =>
  page.$$eval('[data-testid=gap-row]', (trs) =>
    trs.map((tr) => ({ ...tr.dataset, cells: Array.from(tr.cells, (td) => td.textContent) })),
  );

const marks = (page) =>
  page.$$eval('.gap-mark', (els) =>
    els.map((el) => ({ start: el.dataset.start, end: el.dataset.end, title: el.title, error: el.dataset.error })),
  );

async function downloadedReport(page) {
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('[data-testid=report-button]')]);
  expect(download.suggestedFilename()).toBe('metres_filled_report.json');
  return JSON.parse(readFileSync(await download.path(), 'utf8'));
}

// The keys of the core's report (core/src/report.cpp, docs/formats.md).
const REPORT_KEYS = [
  'tool',
  'version',
  'file',
  'output',
  'markers',
  'frames',
  'rate',
  'units',
  'method',
  'max_expected_error_mm',
  'options',
  'filled',
  'not_filled',
  'fill_ms',
  'gaps',
  'suspect_frames',
  'filled_ranges',
  'warnings',
];
const GAP_KEYS = [
  'marker',
  'start',
  'end',
  'first_frame',
  'last_frame',
  'length',
  'method',
  'status',
  'decided_by',
  'over_limit',
  'expected_mean_mm',
  'expected_max_mm',
  'warnings',
  'jump_start',
  'jump_end',
  'expected',
];

describe('units, frames and the report', () => {
  it("a file in metres: the file's frame numbers, errors in mm, the gap row's hooks; the report downloaded is the core's; a review", async () => {
    const b = await openPage(server.url, { initScript: watchPage });
    try {
      expect(await openFile(b.page, 'metres.trc', TRIAL)).toMatch(/^Opened metres\.trc: 1 gap in 1 marker/);
      // before a fill: the overview's tooltip names the file's frames, its data the indices
      expect(await marks(b.page)).toEqual([
        { start: '150', end: '179', title: 'M3: frames 1151–1180', error: undefined },
      ]);

      expect(await fill(b.page, 'auto')).toMatch(/1 of 1 gaps filled$/);
      const gap = await b.page.evaluate(() => {
        const g = window.gapless.state.filled.report.gaps[0];
        return {
          method: g.method,
          expectedMeanMm: g.expectedMeanMm,
          alternatives: g.alternatives.map((a) => a.method),
        };
      });
      // in mm, not metres: this smooth motion fills a 30-frame gap to under a micrometre
      // (blend expects 0.0007 mm at this stop), which in
      // metres would read a thousand times less (7e-7)
      expect(gap.expectedMeanMm).toBeGreaterThan(0.0001);
      expect(gap.expectedMeanMm).toBeLessThan(25);
      const shown = `${gap.expectedMeanMm.toFixed(2)} mm`;
      const [row] = await gapRows(b.page);
      expect(row).toMatchObject({
        testid: 'gap-row',
        marker: '2',
        start: '150',
        end: '179',
        status: 'filled',
        warnings: '0',
        expectedMm: String(gap.expectedMeanMm),
      });
      expect(['good', 'fair', 'poor']).toContain(row.quality);
      // Marker, First frame, Last frame, Frames, Seconds, Method, Status, Expected error
      expect(row.cells.slice(0, 8)).toEqual(['M3', '1151', '1180', '30', '0.3', gap.method, 'filled', shown]);
      const [mark] = await marks(b.page);
      expect(mark.title).toMatch(/^M3: frames 1151–1180 · filled by \w+, expected error /);
      expect(mark.title).toContain(`expected error ${shown} (max `);
      expect(mark.title).not.toMatch(METRES);
      const table = await b.page.textContent('[data-testid=gap-table]');
      expect(table).not.toMatch(METRES);

      // the report: the core's keys and values, as the module writes them for the same fill
      const report = await downloadedReport(b.page);
      expect(Object.keys(report)).toEqual(REPORT_KEYS);
      expect(report).toMatchObject({ tool: 'gapless', file: 'metres.trc', output: 'metres_filled.trc', units: 'm' });
      expect(Object.keys(report.gaps[0])).toEqual(expect.arrayContaining(GAP_KEYS));
      expect(report.gaps[0]).toMatchObject({
        marker: 'M3',
        start: 150,
        end: 179,
        first_frame: 1151,
        last_frame: 1180,
        status: 'filled',
        decided_by: 'auto',
      });
      expect(report.gaps[0].expected_mean_mm).toBeCloseTo(gap.expectedMeanMm, 4);
      expect(report.filled_ranges).toEqual({ M3: [[1151, 1180]] });
      const options = await b.page.evaluate(() => window.gapless.state.filled.options);
      const context = { file: 'metres.trc', output: 'metres_filled.trc', alternatives: true };
      const core = JSON.parse((await moduleEngine()).fill(TRIAL, options, null, context).reportJson);
      delete core.fill_ms;
      delete report.fill_ms;
      expect(report).toEqual(core);

      // a review: the fill's other candidates were kept; choose one, then reject, then mark no data
      const other = gap.alternatives.find((m) => m !== gap.method);
      expect(other).toBeTruthy();
      const review = (decisions) =>
        afterRequest(b.page, () => b.page.evaluate((d) => void window.gapless.session.review(d), decisions));
      expect(await review([{ gap: 0, action: 'choose', method: other }])).toBe('Review applied: 1 of 1 gaps filled');
      expect((await gapRows(b.page))[0]).toMatchObject({ status: 'filled', cells: expect.arrayContaining([other]) });
      expect((await downloadedReport(b.page)).gaps[0]).toMatchObject({ method: other, decision: 'chosen' });
      expect(await review([{ gap: 0, action: 'reject', why: 'a marker swap' }])).toBe(
        'Review applied: 0 of 1 gaps filled',
      );
      const rejected = (await gapRows(b.page))[0];
      expect(rejected).toMatchObject({ status: 'rejected', quality: 'unfilled' });
      expect(rejected.cells[6]).toBe('not filled: rejected by the user: a marker swap');
      expect((await downloadedReport(b.page)).gaps[0]).toMatchObject({
        decided_by: 'user',
        decision: 'rejected',
        decision_why: 'a marker swap',
        status: 'not filled: rejected by the user: a marker swap',
      });
      await review([{ gap: 0, action: 'no-data' }]);
      expect((await gapRows(b.page))[0]).toMatchObject({ status: 'no-data', quality: 'unfilled' });
      // the file downloaded now leaves the gap empty
      const [download] = await Promise.all([
        b.page.waitForEvent('download'),
        b.page.click('[data-testid=download-button]'),
      ]);
      const filledRow = readFileSync(await download.path(), 'utf8')
        .split('\n')
        .find((l) => l.startsWith('1151\t'));
      expect(filledRow.split('\t').slice(8, 11)).toEqual(['', '', '']);
      expect(await b.page.evaluate(() => window.__csp)).toEqual([]);
      expect(b.errors).toEqual([]);
    } finally {
      await b.close();
    }
  });

  it('the batch table gives each file its expected error in mm (files in metres)', async () => {
    const b = await openPage(server.url);
    try {
      const before = await batchRequest(b.page);
      // Gaps long enough that their expected errors are tenths of a millimetre: a
      // table in metres would show them as 0.00 (this smooth motion fills short
      // gaps to micrometres).
      await dropFiles(b.page, [
        ['one.trc', metresTrc({ gaps: [[2, 100, 150]] })],
        ['two.trc', metresTrc({ gaps: [[5, 100, 150]] })],
      ]);
      expect(await waitForBatch(b.page, before)).toMatchObject({ state: 'done', done: '2' });
      const head = await b.page.$$eval('[data-testid=batch-table] thead th', (ths) => ths.map((th) => th.textContent));
      const col = head.indexOf('Expected error');
      expect(col).toBeGreaterThan(0);
      const rows = await b.page.$$eval('[data-testid=batch-table] tbody tr', (trs) =>
        trs.map((tr) => Array.from(tr.cells, (td) => td.textContent)),
      );
      const lines = await b.page.evaluate(() => window.gapless.batch.entries.map((e) => e.result.summaryLine));
      for (const [i, line] of lines.entries()) {
        // the summary line's mean expected error (mm) and units, as the core wrote them
        const cells = line.trim().split(',');
        expect(cells[7]).toBe('m');
        expect(rows[i][col]).toBe(`${Number(cells[6]).toFixed(2)} mm`);
        expect(Number(cells[6])).toBeGreaterThan(0.1);
      }
      expect(b.errors).toEqual([]);
    } finally {
      await b.close();
    }
  });
});
