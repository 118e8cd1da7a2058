// Review decisions that last (issue 14): the reason typed with a decision
// goes with it to the core (decision_why), into the gap's row, its tooltip
// and the downloaded report; and a new fill of the same trial keeps the
// decisions whose gap is still the same, applied again by the core, and
// says how many were kept and which were dropped. Chromium against dist/, a
// synthetic trial; every wait is on the page's state, never a fixed sleep.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { afterRequest, statusRequest, waitForRequest } from './browser.js';
import { chooseMethod, fill, openFile, openPage, serveDist, watchPage } from './setup.js';
import { metresTrc } from './synthetic.js';

const server = serveDist();

const TRIAL = metresTrc({
  gaps: [
    [2, 150, 30],
    [5, 60, 20],
    [1, 300, 25],
  ],
});

const row = (page, gap) =>
  page.$eval(`[data-testid=gap-row][data-gap="${gap}"]`, (tr) => ({
    ...tr.dataset,
    title: tr.title,
    why: tr.dataset.why ?? null,
    shown: tr.querySelector('[data-testid=gap-why]')?.textContent ?? null,
    text: tr.textContent,
  }));

const rowHas = (page, gap, attr, value) =>
  page.waitForFunction(
    ([gap, attr, value]) =>
      document.querySelector(`[data-testid=gap-row][data-gap="${gap}"]`)?.getAttribute(attr) === value,
    [gap, attr, value],
  );

const select = async (page, gap) => {
  await page.click(`[data-testid=gap-row][data-gap="${gap}"] td`);
  await rowHas(page, gap, 'aria-selected', 'true');
};

// A candidate of gap `gap` (selected) other than the one that filled it.
const otherMethod = async (page, gap) => {
  const { method } = await row(page, gap);
  const values = await page.$$eval('[data-testid=gap-choose] option', (os) => os.map((o) => o.value).filter(Boolean));
  return values.find((v) => v !== method);
};

const decisions = (page) => page.evaluate(() => window.gapless.state.review.decisions);
const coreReport = (page) => page.evaluate(() => JSON.parse(window.gapless.state.filled.reportJson));

// A fill (the Fill button) and the review request that re-applies the
// decisions it kept, both finished. -> the carry note's data.
async function refill(page) {
  const before = await statusRequest(page);
  await page.click('[data-testid=fill-button]');
  await waitForRequest(page, before); // the fill
  await waitForRequest(page, before + 1); // the review it starts
  return page.$eval('[data-testid=review-carry]', (p) => ({ ...p.dataset, hidden: p.hidden, text: p.textContent }));
}

describe('review decisions', () => {
  it('a reason goes with the next decision: the row, its tooltip, the report’s decision_why', async () => {
    const b = await openPage(server.url, { initScript: watchPage });
    try {
      await openFile(b.page, 'metres.trc', TRIAL);
      expect(await fill(b.page, 'auto')).toMatch(/3 of 3 gaps filled$/);
      const why0 = 'M3 swapped with M4 here';
      const why1 = 'checked against the video';
      const why2 = 'rigid follows the thigh better';

      // typed, then Reject: the reason is the core's, shown on the row; the field is emptied
      await select(b.page, 0);
      await b.page.fill('[data-testid=gap-reason]', `  ${why0} `);
      await afterRequest(b.page, () => b.page.click('[data-testid=gap-reject]'));
      await rowHas(b.page, 0, 'data-why', why0);
      const r0 = await row(b.page, 0);
      // (a rejected gap's status is the core's reason, which ends with the user's)
      expect(r0).toMatchObject({ status: 'rejected', why: why0 });
      expect(r0.text).toContain(`rejected by the user: ${why0}`);
      expect(r0.title).toContain(`your reason: ${why0}`);
      expect(await b.page.inputValue('[data-testid=gap-reason]')).toBe('');
      expect(await b.page.textContent('[data-testid=review-selection]')).toContain(`“${why0}”`);

      // typed, then the A key (from the row): the accept carries it
      await b.page.fill('[data-testid=gap-reason]', why1);
      await select(b.page, 1);
      await afterRequest(b.page, () => b.page.keyboard.press('a'));
      await rowHas(b.page, 1, 'data-why', why1);
      expect(await row(b.page, 1)).toMatchObject({ status: 'accepted', shown: `“${why1}”` });

      // another candidate's fill, with a reason
      await select(b.page, 2);
      await b.page.fill('[data-testid=gap-reason]', why2);
      const other = await otherMethod(b.page, 2);
      await afterRequest(b.page, () => b.page.selectOption('[data-testid=gap-choose]', other));
      await rowHas(b.page, 2, 'data-why', why2);
      expect(await decisions(b.page)).toEqual([
        { gap: 0, action: 'reject', why: why0 },
        { gap: 1, action: 'accept', why: why1 },
        { gap: 2, action: 'choose', method: other, why: why2 },
      ]);

      // the downloaded report
      const [d] = await Promise.all([b.page.waitForEvent('download'), b.page.click('[data-testid=report-button]')]);
      const report = JSON.parse(readFileSync(await d.path(), 'utf8'));
      expect(report.gaps.map((g) => [g.decided_by, g.decision, g.decision_why])).toEqual([
        ['user', 'rejected', why0],
        ['user', 'accepted', why1],
        ['user', 'chosen', why2],
      ]);

      // a decision without a reason has none; undo brings the reason back with the decision
      await select(b.page, 0);
      await afterRequest(b.page, () => b.page.click('[data-testid=gap-no-data]'));
      await rowHas(b.page, 0, 'data-status', 'no-data');
      expect((await row(b.page, 0)).why).toBe(null);
      expect((await coreReport(b.page)).gaps[0].decision_why).toBeUndefined();
      await afterRequest(b.page, () => b.page.keyboard.press('z'));
      await rowHas(b.page, 0, 'data-why', why0);
      expect(b.errors).toEqual([]);
    } finally {
      await b.close();
    }
  });

  it('a new fill keeps the decisions whose gap is the same and says which it dropped', async () => {
    const b = await openPage(server.url, { initScript: watchPage });
    try {
      await openFile(b.page, 'metres.trc', TRIAL);
      expect(await fill(b.page, 'auto')).toMatch(/3 of 3 gaps filled$/);
      expect(await b.page.isHidden('[data-testid=review-carry]')).toBe(true);
      await select(b.page, 0);
      await b.page.fill('[data-testid=gap-reason]', 'swap');
      await afterRequest(b.page, () => b.page.click('[data-testid=gap-reject]'));
      await select(b.page, 1);
      await afterRequest(b.page, () => b.page.selectOption('[data-testid=gap-choose]', 'linear'));
      await select(b.page, 2);
      await afterRequest(b.page, () => b.page.click('[data-testid=gap-accept]'));
      await rowHas(b.page, 2, 'data-status', 'accepted');
      const made = await decisions(b.page);
      expect(made).toHaveLength(3);

      // other options, the same gaps: all three kept, and the core applied them again
      await b.page.fill('[data-testid=max-expected-error]', '40');
      const kept = await refill(b.page);
      expect(kept).toMatchObject({ hidden: false, kept: '3', dropped: '0' });
      expect(kept.text).toMatch(/^Kept 3 review decisions/);
      expect(await decisions(b.page)).toEqual(made);
      const again = await coreReport(b.page);
      expect(again.max_expected_error_mm).toBe(40);
      expect(again.gaps.map((g) => [g.decision, g.decision_why ?? null])).toEqual([
        ['rejected', 'swap'],
        ['chosen', null],
        ['accepted', null],
      ]);
      expect(again.gaps[1].method).toBe('linear');
      expect((await row(b.page, 0)).status).toBe('rejected');
      expect((await row(b.page, 1)).method).toBe('linear');

      // a single method: linear is no candidate of a spline fill, so that choice is dropped
      await chooseMethod(b.page, 'spline');
      const carried = await refill(b.page);
      expect(carried).toMatchObject({ kept: '2', dropped: '1' });
      expect(carried.text).toMatch(
        /Kept 2 review decisions.*Dropped 1 decision: M3 1151–1180 \(choose linear: linear did not fill it this time\)/,
      );
      expect(await decisions(b.page)).toEqual([made[0], made[2]]);
      await rowHas(b.page, 0, 'data-status', 'rejected');
      await rowHas(b.page, 2, 'data-status', 'accepted');
      expect(await row(b.page, 1)).toMatchObject({ status: 'filled', method: 'spline' });
      expect((await coreReport(b.page)).gaps.map((g) => g.decided_by)).toEqual(['user', 'auto', 'user']);

      // one undo takes back what was kept
      await b.page.focus('[data-testid=gap-row]');
      await afterRequest(b.page, () => b.page.keyboard.press('z'));
      await rowHas(b.page, 0, 'data-status', 'filled');
      await rowHas(b.page, 2, 'data-status', 'filled');
      expect(await decisions(b.page)).toEqual([]);

      // a fill with no decisions to keep says nothing
      expect(await fill(b.page)).toMatch(/3 of 3 gaps filled$/);
      expect(await b.page.isHidden('[data-testid=review-carry]')).toBe(true);
      expect(await decisions(b.page)).toEqual([]);
      expect(b.errors).toEqual([]);
    } finally {
      await b.close();
    }
  });
});
