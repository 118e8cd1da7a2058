// The notes about the whole trial, and "0, 0, 0 is a gap": the page's --zeros-missing. Offered when the open TRC
// has a marker at exactly 0, 0, 0; ticked, the file is read again with those
// samples as gaps, and the filled download is the native CLI's with
// --zeros-missing, byte for byte. Chromium against dist/.
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { afterRequest } from './browser.js';
import { PCA_R2, cliFill, fill, nativeCli, openFile, openPage, serveDist } from './setup.js';
import { metresTrc, zerosTrc } from './synthetic.js';

const cli = nativeCli('e2e read options');
const server = serveDist();
const work = mkdtempSync(join(tmpdir(), 'gapless-e2e-read-'));
afterAll(() => rmSync(work, { recursive: true, force: true }));

const ZEROS = zerosTrc();
const label = '#zeros-missing-label';
const box = '[data-testid=zeros-missing]';

describe('notes about the whole trial (e2e)', () => {
  it("the reader's notes and the fill's notes about the trial stay in view after a fill", async () => {
    const b = await openPage(server.url);
    try {
      const { page } = b;
      const notes = async () =>
        (await page.isVisible('[data-testid=trial-notes]')) ? await page.textContent('[data-testid=trial-notes]') : '';
      await openFile(page, 'zeros-gap.trc', zerosTrc({ gaps: [[5, 100, 8]] }));
      expect(await notes()).toMatch(/^Reading: marker .* is exactly 0, 0, 0 in /);
      expect(await fill(page, 'linear')).toMatch(/^Fill took/);
      expect(await notes()).toMatch(/^Reading: marker .* is exactly 0, 0, 0 in /);
      // every marker has a gap: the CLI warns that each PCA centres on the markers it uses
      const allGaps = metresTrc({ gaps: [0, 1, 2, 3, 4, 5, 6, 7].map((m) => [m, 50 + 20 * m, 10]) });
      await openFile(page, 'all-gapped.trc', allGaps);
      expect(await notes()).toBe('');
      expect(await fill(page, 'pca-r2', { validate: false })).toMatch(/^Fill took/);
      expect(await notes()).toContain(
        'Fill: no marker is measured in every frame: each PCA centres on the markers it uses',
      );
      if (cli) {
        const input = join(work, 'all-gapped.trc');
        writeFileSync(input, allGaps);
        const r = spawnSync(cli, ['fill', input, '-o', `${input}.out.trc`, ...PCA_R2], { encoding: 'utf8' });
        expect(r.stderr).toContain('no marker is measured in every frame: each PCA centres on the markers it uses');
      }
    } finally {
      await b.close();
    }
  });
});

describe('0, 0, 0 is a gap (e2e)', () => {
  it('is offered for zeros, reads them as gaps when ticked, and fills as the CLI does', async () => {
    const b = await openPage(server.url);
    try {
      const { page } = b;
      // a file without zeros: not offered
      expect(await openFile(page, 'metres.trc', metresTrc())).toMatch(/^Opened metres\.trc: 1 gap in 1 marker/);
      expect(await page.isVisible(label)).toBe(false);

      // zeros read as positions: offered, unticked, and the note names it
      expect(await openFile(page, 'zeros.trc', ZEROS)).toBe('Opened zeros.trc: no gaps.');
      expect(await page.isVisible(label)).toBe(true);
      expect(await page.isChecked(box)).toBe(false);
      const note = await page.textContent('[data-testid=error]');
      expect(note).toMatch(/exactly 0, 0, 0 .*tick "0, 0, 0 is a gap" beside Open file/);
      expect(note).not.toMatch(/--zeros-missing/);

      // ticked: the same file read again, its zeros now 2 gaps
      const reread = await afterRequest(page, () => page.check(box));
      expect(reread).toBe('Opened zeros.trc: 2 gaps in 2 markers. Choose a method and fill.');
      expect(await page.isVisible(label)).toBe(true);

      expect(await fill(page, 'linear')).toMatch(/^Fill took \d+ ms: 2 of 2 gaps filled$/);
      const [download] = await Promise.all([
        page.waitForEvent('download'),
        page.click('[data-testid=download-button]'),
      ]);
      expect(download.suggestedFilename()).toBe('zeros_filled.trc');
      const downloaded = readFileSync(await download.path(), 'utf8');
      expect(downloaded).not.toBe(ZEROS);
      if (!cli) console.warn('e2e read options: SKIPPING the byte comparison with the CLI (no native CLI)');
      else {
        const input = join(work, 'zeros.trc');
        writeFileSync(input, ZEROS);
        expect(downloaded).toBe(cliFill(cli, input, ['--method', 'linear', '--zeros-missing']).text);
      }

      // a later file is read the same way while it stays ticked
      const later = zerosTrc({ zeros: [[0, 20, 5]] });
      expect(await openFile(page, 'later.trc', later)).toBe(
        'Opened later.trc: 1 gap in 1 marker. Choose a method and fill.',
      );
      expect(await page.isChecked(box)).toBe(true);

      // unticked: read again as positions; offered still (it has zeros)
      expect(await afterRequest(page, () => page.uncheck(box))).toBe('Opened later.trc: no gaps.');
      expect(await page.isVisible(label)).toBe(true);
      // and a file without zeros hides it again
      await openFile(page, 'metres.trc', metresTrc());
      expect(await page.isVisible(label)).toBe(false);
    } finally {
      await b.close();
    }
  });
});
