// The page's failure paths in Chromium (issue 7 items 3-4): each shows a
// specific message in the error element and leaves the page usable (a file
// opens and fills afterwards), and in none does a request leave the origin.
import { mkdtempSync, readFileSync, rmSync, truncateSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { gzipSync } from 'node:zlib';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { GAPPY_TRIAL } from '../../scripts/web/data.mjs';
import { foreignRequests, statusRequest, statusText, waitForRequest } from './browser.js';
import { chooseMethod, coreReadError, fill, openFile, openPage, recordings, serveDist } from './setup.js';
import { TINY_TRC, dropFiles, tinyPng, writeBigTrc, zipOf } from './synthetic.js';

const { data } = recordings('e2e failures', 'the steps on real recordings');

const work = mkdtempSync(join(tmpdir(), 'gapless-failures-'));
const BIG = join(work, 'big.trc');
const server = serveDist();
let origin;

beforeAll(() => {
  origin = server.origin;
  // 120 markers x 4000 frames (10 MB), 161 gaps in 60 markers: an auto fill
  // of several seconds in wasm, with a progress message per marker.
  writeBigTrc(BIG, 120, 4000);
});

afterAll(() => rmSync(work, { recursive: true, force: true }));

// Linear fills the big trial's interior gaps; 3 touch the first or last frame.
const BIG_LINEAR = /^Fill took \d+ ms: 3 of 161 gaps not filled, 158 filled$/;

const OUT_OF_MEMORY = 'out of memory (the trial is too large for this browser tab)';

// Counts File reads, to prove a refused file was never read into memory.
const countReads = () => {
  window.__reads = [];
  const read = File.prototype.arrayBuffer;
  File.prototype.arrayBuffer = function () {
    window.__reads.push(this.name);
    return read.call(this);
  };
};

// (every wait after an action is for the request that action started, see
// browser.js: never text the step before may have left)
const start = () => openPage(server.url, { initScript: countReads });

// The error element once it shows text matching `pattern`.
async function errorMatching(page, pattern) {
  await page.waitForFunction(
    ([source, flags]) => {
      const el = document.querySelector('[data-testid=error]');
      return !el.hidden && new RegExp(source, flags).test(el.textContent);
    },
    [pattern.source, pattern.flags],
    { timeout: 60000 },
  );
  expect(await page.isVisible('[data-testid=error]')).toBe(true);
  return (await page.textContent('[data-testid=error]')).trim();
}

// Still usable: a small file opens (clearing the error) and fills.
async function expectUsable(page) {
  expect(await openFile(page, 'tiny.trc', TINY_TRC)).toMatch(/^Opened tiny\.trc: 1 gap in 1 marker/);
  expect(await page.isHidden('[data-testid=error]')).toBe(true);
  expect(await fill(page, 'linear')).toMatch(/1 of 1 gaps filled$/);
  expect(await page.locator('[data-testid=gap-table] tbody tr').count()).toBe(1);
}

// Starts an auto fill of the big trial and resolves once progress shows it
// is under way inside the worker. -> the fill's request number.
async function startLongFill(page) {
  expect(await openFile(page, BIG)).toMatch(/^Opened big\.trc: 161 gaps in 60 markers/);
  await chooseMethod(page, 'auto');
  const before = await statusRequest(page);
  await page.click('[data-testid=fill-button]');
  const { request } = await waitForRequest(page, before, {
    states: ['busy'],
    text: /^Filling… \d+ % \(/,
    timeout: 60000,
  });
  return request;
}

describe('failure paths', () => {
  it('an unreadable file: a truncated TRC names the line; the open trial stays', async () => {
    const b = await start();
    try {
      // cut inside the header
      const cut = TINY_TRC.slice(0, TINY_TRC.indexOf('Frame#') - 1);
      expect(await openFile(b.page, 'cut.trc', cut)).toBe('Could not open cut.trc.');
      expect(await errorMatching(b.page, /cut\.trc/)).toBe(
        `Cannot read "cut.trc": line 4: the header ends early; a TRC needs the PathFileType line, ` +
          `the header keys and values, and the 'Frame#' marker-name row.`,
      );
      expect(await b.page.isDisabled('[data-testid=fill-button]')).toBe(true);

      // with a trial open, a bad file leaves it open and fillable
      expect(await openFile(b.page, 'tiny.trc', TINY_TRC)).toMatch(/^Opened tiny\.trc/);
      expect(await openFile(b.page, 'cut.trc', cut)).toBe('Could not open cut.trc; still showing tiny.trc.');
      expect(await errorMatching(b.page, /line 4: the header ends early/)).toMatch(/^Cannot read "cut\.trc"/);
      expect(await b.page.isEnabled('[data-testid=fill-button]')).toBe(true);
      expect(await fill(b.page, 'linear')).toMatch(/1 of 1 gaps filled$/);

      if (data) {
        // a real recording cut mid-row: it opens, and the reader's note names the line
        const real = readFileSync(join(data, GAPPY_TRIAL)).subarray(0, 20000);
        expect(await openFile(b.page, 'cut-real.trc', real)).toMatch(/^Opened cut-real\.trc/);
        const note = await errorMatching(b.page, /NumFrames/);
        expect(note).toBe(
          `Opened "cut-real.trc" with a note: line 3: NumFrames says '464' but the file has 126 data rows; using the rows.`,
        );
        expect(await b.page.$eval('[data-testid=error]', (el) => el.classList.contains('notice'))).toBe(true);
      }
      await expectUsable(b.page);
      expect(foreignRequests(b.requests, origin)).toEqual([]);
      expect(b.errors).toEqual([]);
    } finally {
      await b.close();
    }
  });

  // What a file holds is the core's to say (its reader names images, PDFs,
  // archives, MATLAB files, UTF-16 text...): the page shows that sentence as
  // it is, once, and adds nothing of its own.
  it("wrong files (an image, a PDF, archives, a MATLAB file, UTF-16 text): the core's sentence, once", async () => {
    const b = await start();
    try {
      const mat = data
        ? readFileSync(join(data, 'federolf2013/OneLegBalancing_18seconds_noGaps.mat'))
        : Buffer.concat([Buffer.from('MATLAB 5.0 MAT-file, Platform: GLNXA64'.padEnd(116)), Buffer.alloc(12)]);
      const cases = [
        ['photo.png', tinyPng(), /^byte 1: a PNG image, not a marker file\b/],
        ['paper.pdf', Buffer.from('%PDF-1.4\n1 0 obj\n<< /Type /Catalog >>\n'), /^byte 1: a PDF document\b/],
        ['tiny.trc.gz', gzipSync(TINY_TRC), /^byte 1: a gzip-compressed file\b.*\bdecompress\b/],
        ['trial.zip', zipOf('trial.trc', TINY_TRC), /^byte 1: a ZIP archive\b.*\bunzip\b/],
        ['OneLegBalancing.mat', mat, /^byte 1: a MATLAB \.mat file\b/],
        [
          'unicode.trc',
          Buffer.from(`\uFEFF${TINY_TRC}`, 'utf16le'),
          /^byte 1: the file is UTF-16 text; save it as UTF-8\b/,
        ],
      ];
      for (const [name, bytes, kind] of cases) {
        const core = await coreReadError(bytes);
        expect(core).toMatch(kind);
        expect(await openFile(b.page, name, bytes)).toBe(`Could not open ${name}.`);
        const shown = await errorMatching(b.page, new RegExp(name.replace(/\./g, '\\.')));
        expect(shown).toBe(`Cannot read "${name}": ${core.replace(/[.\s]+$/, '')}.`);
        // one sentence, and nothing of the page's own besides the file's name
        expect(shown.split(/[.!?] +(?=[A-Z])/)).toHaveLength(1);
        expect(shown).not.toMatch(/looks like|Gapless reads/);
        expect(await b.page.isDisabled('[data-testid=fill-button]')).toBe(true);
      }
      await expectUsable(b.page);
      // and with a trial open, a PNG keeps it
      expect(await openFile(b.page, 'photo.png', tinyPng())).toBe('Could not open photo.png; still showing tiny.trc.');
      expect(await b.page.isEnabled('[data-testid=fill-button]')).toBe(true);
      expect(foreignRequests(b.requests, origin)).toEqual([]);
      expect(b.errors).toEqual([]);
    } finally {
      await b.close();
    }
  });

  // Issue 11 item 10: the page appended its own explanation to the reader's
  // message ('empty file. It looks like an empty file.').
  it('an empty file, a blank one and a binary one: the problem said once, in one sentence', async () => {
    const b = await start();
    try {
      // how often `word` occurs outside the quoted file name
      const once = (text, word) => (text.replace(/"[^"]*"/g, '""').match(new RegExp(word, 'gi')) || []).length;
      expect(await openFile(b.page, 'empty.trc', Buffer.alloc(0))).toBe('Could not open empty.trc.');
      const empty = await errorMatching(b.page, /empty\.trc/);
      const zero = await coreReadError(Buffer.alloc(0));
      expect(zero).toMatch(/^empty file \(0 bytes\)$/);
      expect(empty).toBe(`Cannot read "empty.trc": ${zero}.`);
      expect(once(empty, 'empty\\b')).toBe(1);

      expect(await openFile(b.page, 'blank.trc', ' \n\n\t\n')).toBe('Could not open blank.trc.');
      const blank = await errorMatching(b.page, /blank\.trc/);
      expect(blank).toBe(`Cannot read "blank.trc": ${await coreReadError(Buffer.from(' \n\n\t\n'))}.`);
      expect(blank).toMatch(/^Cannot read "blank\.trc": [^]*\bempty\b[^]*[^.]\.$/);
      expect(once(blank, 'empty\\b')).toBe(1);
      expect(blank).not.toMatch(/\. It looks like/);

      // NUL bytes: the reader says it is not text; the page adds no "binary file" to that
      expect(await openFile(b.page, 'nul.csv', Buffer.from('abc\0def,1,2\n'))).toBe('Could not open nul.csv.');
      const nul = await errorMatching(b.page, /nul\.csv/);
      expect(nul).toBe(`Cannot read "nul.csv": ${await coreReadError(Buffer.from('abc\0def,1,2\n'))}.`);
      expect(nul).toMatch(/^Cannot read "nul\.csv": [^]*[^.]\.$/);
      expect(nul.split('. ')).toHaveLength(1);
      expect(once(nul, 'not a text file') + once(nul, 'binary')).toBe(1);

      // with a trial open, an empty file keeps it
      expect(await openFile(b.page, 'tiny.trc', TINY_TRC)).toMatch(/^Opened tiny\.trc/);
      expect(await openFile(b.page, 'empty.trc', Buffer.alloc(0))).toBe(
        'Could not open empty.trc; still showing tiny.trc.',
      );
      expect(await errorMatching(b.page, /empty\.trc/)).toBe(`Cannot read "empty.trc": ${zero}.`);
      expect(await b.page.isEnabled('[data-testid=fill-button]')).toBe(true);
      await expectUsable(b.page);
      expect(foreignRequests(b.requests, origin)).toEqual([]);
      expect(b.errors).toEqual([]);
    } finally {
      await b.close();
    }
  });

  it('a file over 200 MB is refused before it is read, saying the limit and why', async () => {
    const huge = join(work, 'huge.trc');
    writeFileSync(huge, '');
    truncateSync(huge, 201 * 1024 * 1024); // sparse: no disk used
    const b = await start();
    try {
      expect(await openFile(b.page, huge)).toBe('Could not open huge.trc.');
      expect(await errorMatching(b.page, /huge\.trc/)).toBe(
        `"huge.trc" is 201 MB, over the 200 MB limit. The fill runs in this tab's WebAssembly memory ` +
          `(wasm32: 2–4 GB at most), which must hold the file, the parsed trial and the PCA's working copies. ` +
          `Split the trial into shorter parts and fill each.`,
      );
      expect(await b.page.evaluate(() => window.__reads)).toEqual([]);
      await expectUsable(b.page);
      expect(await b.page.evaluate(() => window.__reads)).toEqual(['tiny.trc']);
      expect(foreignRequests(b.requests, origin)).toEqual([]);
      expect(b.errors).toEqual([]);
    } finally {
      await b.close();
      rmSync(huge, { force: true });
    }
  });

  it('the worker crashes (an uncaught error inside it): the page says so, a fresh worker fills', async () => {
    const b = await start();
    try {
      expect(await openFile(b.page, 'tiny.trc', TINY_TRC)).toMatch(/^Opened tiny\.trc/);
      const [worker] = b.page.workers();
      expect(worker).toBeTruthy();
      await worker.evaluate(() => {
        setTimeout(() => {
          throw new Error('simulated crash');
        }, 0);
      });
      const message = await errorMatching(b.page, /fill engine stopped/);
      expect(message).toMatch(
        /^The fill engine stopped: (Uncaught )?Error: simulated crash\. A fresh one was started and your file is still open; you can fill again\.$/,
      );
      expect(await statusText(b.page)).toBe('The fill engine was restarted.');
      expect(await b.page.evaluate(() => window.gapless.client.restarts)).toBe(1);
      // the file is sent to the new worker and filled
      expect(await fill(b.page, 'linear')).toMatch(/1 of 1 gaps filled$/);
      expect(await b.page.isHidden('[data-testid=error]')).toBe(true);

      // an error event while a fill runs: the fill fails with the message, then works again
      const filling = await startLongFill(b.page);
      await b.page.evaluate(() =>
        window.gapless.client.worker.dispatchEvent(new ErrorEvent('error', { message: 'simulated crash mid-fill' })),
      );
      expect(await waitForRequest(b.page, filling - 1)).toMatchObject({
        request: filling,
        state: 'error',
        text: 'Fill failed: the fill engine stopped.',
      });
      expect(await errorMatching(b.page, /mid-fill/)).toBe(
        'The fill engine stopped: simulated crash mid-fill. A fresh one was started and your file is still open; you can fill again.',
      );
      expect(await b.page.evaluate(() => window.gapless.client.restarts)).toBe(2);
      expect(await b.page.isEnabled('[data-testid=fill-button]')).toBe(true);
      expect(await b.page.isDisabled('[data-testid=cancel-button]')).toBe(true);
      await expectUsable(b.page);
      expect(foreignRequests(b.requests, origin)).toEqual([]);
    } finally {
      await b.close();
    }
  });

  it('out of memory in the worker (wasm memory refuses to grow): the message, a restart, a fill after', async () => {
    const b = await start();
    try {
      expect(await openFile(b.page, BIG)).toMatch(/^Opened big\.trc/);
      // What a tab that cannot give more memory does: WebAssembly.Memory.grow
      // fails, malloc returns null, the core's allocation throws bad_alloc
      // and the bindings answer "out of memory".
      const [worker] = b.page.workers();
      await worker.evaluate(() => {
        WebAssembly.Memory.prototype.grow = function () {
          throw new RangeError('WebAssembly.Memory.grow(): Maximum memory size exceeded');
        };
      });
      expect(await fill(b.page, 'auto')).toBe('Fill failed: out of memory.');
      expect(await errorMatching(b.page, /out of memory/)).toBe(
        `The fill engine stopped: ${OUT_OF_MEMORY}. It was restarted to free its memory and your file is still open. ` +
          'Try a single method instead of auto, or a shorter part of the trial.',
      );
      expect(await b.page.evaluate(() => window.gapless.client.restarts)).toBe(1);
      // the fresh worker (unpatched memory) is given the file again and fills it
      expect(await fill(b.page, 'linear')).toMatch(BIG_LINEAR);
      expect(await b.page.isHidden('[data-testid=error]')).toBe(true);
      expect(await b.page.locator('[data-testid=gap-table] tbody tr').count()).toBeGreaterThan(100);
      await expectUsable(b.page);
      expect(foreignRequests(b.requests, origin)).toEqual([]);
    } finally {
      await b.close();
    }
  });

  it('Cancel during a long fill stops it at once; the next fill works', async () => {
    const b = await start();
    try {
      const filling = await startLongFill(b.page);
      expect(await b.page.isEnabled('[data-testid=cancel-button]')).toBe(true);
      const t0 = Date.now();
      await b.page.click('[data-testid=cancel-button]');
      expect(await waitForRequest(b.page, filling - 1, { timeout: 10000 })).toMatchObject({
        request: filling,
        state: 'cancelled',
        text: 'Fill cancelled.',
      });
      const cancelMs = Date.now() - t0;
      expect(cancelMs).toBeLessThan(2000);
      expect(await b.page.isHidden('[data-testid=error]')).toBe(true);
      expect(await b.page.$eval('[data-testid=progress]', (p) => p.value)).toBe(0);
      expect(await b.page.locator('[data-testid=gap-table] tbody tr').count()).toBe(0);
      expect(await b.page.isDisabled('[data-testid=cancel-button]')).toBe(true);
      expect(await b.page.isEnabled('[data-testid=fill-button]')).toBe(true);
      // the same trial, again, with a quick method: a fresh worker is sent the file
      expect(await fill(b.page, 'linear')).toMatch(BIG_LINEAR);
      await expectUsable(b.page);
      expect(foreignRequests(b.requests, origin)).toEqual([]);
      expect(b.errors).toEqual([]);
    } finally {
      await b.close();
    }
  });

  it('a second file dropped during a fill: the fill is abandoned, the new file shown, a message says so', async () => {
    const b = await start();
    try {
      const filling = await startLongFill(b.page);
      // (a wait on text here could be answered by the fill's own progress,
      // which kept coming until the drop was read)
      await dropFiles(b.page, [['dropped.trc', TINY_TRC]]);
      const opened = await waitForRequest(b.page, filling, { timeout: 20000 });
      expect(opened.state).toBe('done');
      expect(opened.text).toMatch(/^Opened dropped\.trc: 1 gap in 1 marker/);
      expect(await errorMatching(b.page, /was stopped/)).toBe(
        'The fill of "big.trc" was stopped because "dropped.trc" was opened; nothing from it was kept.',
      );
      expect(await b.page.textContent('#summary')).toMatch(/Filedropped\.trc/);
      expect(await b.page.locator('.gap-row').count()).toBe(2);
      expect(await b.page.locator('[data-testid=gap-table] tbody tr').count()).toBe(0);
      expect(await b.page.isDisabled('[data-testid=cancel-button]')).toBe(true);
      // no late reply of the abandoned fill changes anything
      await b.page.waitForTimeout(500);
      expect(await statusText(b.page)).toMatch(/^Opened dropped\.trc/);
      expect(await fill(b.page, 'linear')).toMatch(/1 of 1 gaps filled$/);
      expect(await b.page.textContent('[data-testid=gap-table] tbody tr td:first-child')).toBe('A');
      await expectUsable(b.page);
      expect(foreignRequests(b.requests, origin)).toEqual([]);
      expect(b.errors).toEqual([]);
    } finally {
      await b.close();
    }
  });
});
