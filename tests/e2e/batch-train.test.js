// Training on other trials in a batch: two trials of one subject dropped
// together, both checked as training, "Fill again, trained on the checked
// trials": each is filled again trained on the other (never on itself), its
// row and its report in the zip say so, and the file has its own frames only.
import { readFileSync } from 'node:fs';
import { strFromU8, unzipSync } from 'fflate';
import { describe, expect, it } from 'vitest';
import { numericRows } from '../../scripts/web/data.mjs';
import { batchRequest, waitForBatch } from './browser.js';
import { openPage, serveDist, watchPage } from './setup.js';
import { dropFiles } from './synthetic.js';

const server = serveDist();

// One subject: 8 markers moving with three shared motions; frames
// [from, from + frames) of its recording, marker `gapped` missing from
// frame `missingFrom` on (-1: none).
function trc({ from = 0, frames = 300, gapped = -1, missingFrom = 0 }) {
  const names = Array.from({ length: 8 }, (_, i) => `M${i + 1}`);
  const lines = [
    'PathFileType\t4\t(X/Y/Z)\tt.trc',
    'DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames',
    `100\t100\t${frames}\t8\tmm\t100\t1\t${frames}`,
    ['Frame#', 'Time', ...names.flatMap((n) => [n, '', ''])].join('\t'),
    ['', '', ...names.flatMap((_, i) => [`X${i + 1}`, `Y${i + 1}`, `Z${i + 1}`])].join('\t'),
    '',
  ];
  for (let k = 0; k < frames; k++) {
    const s = (from + k) / 100;
    const lat = [
      Math.sin(2 * Math.PI * 0.7 * s),
      Math.cos(2 * Math.PI * 0.31 * s),
      Math.sin(2 * Math.PI * 1.3 * s + 0.5),
    ];
    const cells = [k + 1, (k / 100).toFixed(2)];
    for (let m = 0; m < 8; m++)
      for (let a = 0; a < 3; a++) {
        if (m === gapped && k >= missingFrom) {
          cells.push('');
          continue;
        }
        let v = 100 * Math.sin(m * 3 + a) + 20 * s;
        for (let j = 0; j < 3; j++) v += 40 * Math.sin(1 + m * 7 + a * 5 + j * 11) * lat[j];
        cells.push(v.toFixed(5));
      }
    lines.push(cells.join('\t'));
  }
  return lines.join('\n') + '\n';
}

async function tableRows(page) {
  return page.$$eval('[data-testid=batch-table] tbody tr', (trs) =>
    trs.map((tr) => Array.from(tr.cells, (td) => td.textContent)),
  );
}

describe('batch: training on other trials', () => {
  it('checked trials train the others; rows and reports name them', async () => {
    const b = await openPage(server.url, { initScript: watchPage });
    try {
      // a: M3 measured in its first 30 frames only; b: M5 missing from frame 150 on
      const first = await batchRequest(b.page);
      await dropFiles(b.page, [
        ['a.trc', trc({ gapped: 2, missingFrom: 30 })],
        ['b.trc', trc({ from: 300, gapped: 4, missingFrom: 150 })],
      ]);
      expect(await waitForBatch(b.page, first)).toMatchObject({ state: 'done', done: '2' });
      const alone = await tableRows(b.page);
      expect(alone[0][1]).toMatch(/^done: [01] of 1 gaps filled$/);
      expect(await b.page.isDisabled('[data-testid=batch-train]')).toBe(true);

      await b.page.check('[data-testid=batch-train-all]');
      expect(await b.page.$$eval('[data-testid=batch-train-check]', (xs) => xs.map((x) => x.checked))).toEqual([
        true,
        true,
      ]);
      const second = await batchRequest(b.page);
      await b.page.click('[data-testid=batch-train]');
      expect(await waitForBatch(b.page, second)).toMatchObject({ state: 'done', done: '2', trainedOn: '2' });
      const rows = await tableRows(b.page);
      expect(rows.map((r) => r[1])).toEqual([
        'done: 1 of 1 gaps filled · trained on b.trc',
        'done: 1 of 1 gaps filled · trained on a.trc',
      ]);
      expect(rows.map((r) => r[3])).toEqual(['300', '300']);

      const [download] = await Promise.all([
        b.page.waitForEvent('download'),
        b.page.click('[data-testid=batch-download]'),
      ]);
      const zip = unzipSync(readFileSync(await download.path()));
      const report = JSON.parse(strFromU8(zip['a_filled_report.json']));
      expect(report.trained_on).toEqual(['b.trc']);
      expect(report.gaps[0]).toMatchObject({ marker: 'M3', status: 'filled', trained_on: ['b.trc'] });
      expect(report.gaps[0].expected_mean_mm).toBeLessThan(5);
      const filled = numericRows(strFromU8(zip['a_filled.trc'])).filter((r) => r.length === 26);
      expect(filled.length).toBe(300);
      expect(b.errors).toEqual([]);
    } finally {
      await b.close();
    }
  });
});
