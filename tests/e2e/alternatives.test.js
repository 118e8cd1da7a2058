// The other candidates of the gap under review (issue 14): selecting a gap
// draws each candidate's fill but the chosen one faintly in the charts and
// as a ghost marker in the viewer, each labelled with its method and
// expected error in mm (those of the core's report); deselecting it (Esc,
// the × button) removes them. Chromium against dist/, a synthetic trial;
// every wait is on the page's state or its pixels, never a fixed sleep.
import { describe, expect, it } from 'vitest';
import { afterRequest } from './browser.js';
import { fill, openFile, openPage, serveDist, watchPage } from './setup.js';
import { metresTrc } from './synthetic.js';

const server = serveDist();

const TRIAL = metresTrc({
  gaps: [
    [2, 150, 30],
    [5, 60, 20],
    [1, 300, 25],
  ],
});

// What the page shows of the alternatives.
const shown = (page) =>
  page.evaluate(() => {
    const box = document.querySelector('[data-testid=alternatives]');
    const viewer = document.querySelector('[data-testid=viewer]');
    const chart = document.querySelector('[data-testid=chart]');
    return {
      legendHidden: box.hidden,
      legendGap: box.dataset.forGap ?? null,
      legend: [...box.querySelectorAll('[data-testid=alt-legend]')].map((i) => ({
        method: i.dataset.method,
        mm: Number(i.dataset.expectedMm),
        text: i.textContent,
      })),
      ghosts: Number(viewer.dataset.ghosts),
      ghostMethods: viewer.dataset.ghostMethods ? viewer.dataset.ghostMethods.split(',') : [],
      labels: [...document.querySelectorAll('[data-testid=ghost-label]')].map((l) => l.textContent),
      chartLines: Number(chart.dataset.alternatives),
      chartMethods: chart.dataset.alternativeMethods ? chart.dataset.alternativeMethods.split(',') : [],
      window: chart.dataset.window ?? null,
    };
  });

// The pixels of the viewer and the three charts, kept in the page as `name`.
const snapshot = (page, name) =>
  page.evaluate((name) => {
    const read = (src) => {
      const c = document.createElement('canvas');
      c.width = src.width;
      c.height = src.height;
      const ctx = c.getContext('2d');
      ctx.drawImage(src, 0, 0);
      return ctx.getImageData(0, 0, c.width, c.height).data;
    };
    const canvases = [document.querySelector('[data-testid=viewer]'), ...document.querySelectorAll('#chart canvas')];
    (window.__snaps ||= {})[name] = canvases.map(read);
  }, name);

// Waits until the viewer and every chart differ from snapshot `name` in more
// than `min` pixels each (a frame is drawn on the next animation frame).
const waitForChange = (page, name, min = 20) =>
  page.waitForFunction(
    ([name, min]) => {
      const canvases = [document.querySelector('[data-testid=viewer]'), ...document.querySelectorAll('#chart canvas')];
      const before = window.__snaps[name];
      if (canvases.length !== before.length) return false;
      return canvases.every((src, k) => {
        const c = document.createElement('canvas');
        c.width = src.width;
        c.height = src.height;
        const ctx = c.getContext('2d');
        ctx.drawImage(src, 0, 0);
        const now = ctx.getImageData(0, 0, c.width, c.height).data;
        if (now.length !== before[k].length) return false;
        let differ = 0;
        for (let i = 0; i < now.length; i += 4)
          if (
            Math.abs(now[i] - before[k][i]) +
              Math.abs(now[i + 1] - before[k][i + 1]) +
              Math.abs(now[i + 2] - before[k][i + 2]) >
            30
          )
            differ++;
        return differ > min;
      });
    },
    [name, min],
  );

const selected = (page) => page.evaluate(() => window.gapless.state.review.selected);

describe('the other candidates of the gap under review', () => {
  it('drawn faintly in the charts and as labelled ghosts in 3D with the report’s expected errors; gone when deselected', async () => {
    const b = await openPage(server.url, { initScript: watchPage, viewport: { width: 1440, height: 900 } });
    try {
      expect(await openFile(b.page, 'metres.trc', TRIAL)).toMatch(/^Opened metres\.trc: 3 gaps/);
      expect(await fill(b.page, 'auto')).toMatch(/3 of 3 gaps filled$/);
      const none = await shown(b.page);
      expect(none).toMatchObject({ legendHidden: true, legend: [], ghosts: 0, labels: [], chartLines: 0 });

      // N selects the riskiest gap; the views jump to its first frame
      await b.page.keyboard.press('n');
      await b.page.waitForFunction(() => Number(document.querySelector('[data-testid=viewer]').dataset.ghosts) > 0);
      const gap = await selected(b.page);
      const { gaps, reported } = await b.page.evaluate((i) => {
        const s = window.gapless.state.filled;
        const g = s.report.gaps[i];
        return {
          gaps: { method: g.method, marker: g.marker, start: g.start, all: g.alternatives.map((a) => a.method) },
          reported: JSON.parse(s.reportJson).gaps[i],
        };
      }, gap);
      expect(await b.page.evaluate(() => window.gapless.state.frame)).toBe(gaps.start);
      // every candidate that filled it, but the one written
      const others = gaps.all.filter((m) => m !== gaps.method);
      expect(others.length).toBeGreaterThanOrEqual(3);
      const s = await shown(b.page);
      expect(s.legendHidden).toBe(false);
      expect(s.legendGap).toBe(String(gap));
      expect(s.legend.map((l) => l.method)).toEqual(others);
      expect(s.ghosts).toBe(others.length);
      expect(s.ghostMethods).toEqual(others);
      expect(s.chartLines).toBe(others.length);
      expect(s.chartMethods).toEqual(others);
      // the charts show the gap and its surroundings, so the lines can be told apart
      const [lo, hi] = s.window.split('-').map(Number);
      const length = reported.end - reported.start + 1;
      expect(lo).toBe(Math.max(0, reported.start - Math.max(25, length)));
      expect(hi).toBe(Math.min(399, reported.end + Math.max(25, length)));
      // each with its expected mean error as the core's JSON report gives it (mm, to 0.1 µm)
      for (const l of s.legend) {
        const e = reported.expected.find((x) => x.method === l.method);
        expect(Math.abs(l.mm - e.mean_error_mm)).toBeLessThan(1e-4 + 1e-9);
        expect(l.text).toContain(`${l.method} ${e.mean_error_mm.toFixed(2)} mm`);
      }
      expect(s.labels).toEqual(s.legend.map((l) => l.text.trim()));
      expect(s.legend.map((l) => l.method)).not.toContain(reported.method);

      // Esc: none selected; the ghosts and the faint lines are gone from the pixels too
      await snapshot(b.page, 'with');
      await b.page.keyboard.press('Escape');
      await b.page.waitForFunction(() => document.querySelector('[data-testid=viewer]').dataset.ghosts === '0');
      expect(await selected(b.page)).toBe(null);
      expect(await shown(b.page)).toMatchObject({
        legendHidden: true,
        legend: [],
        labels: [],
        chartLines: 0,
        window: null,
      });
      await waitForChange(b.page, 'with');
      expect(await b.page.evaluate(() => window.gapless.state.frame)).toBe(gaps.start);

      // a click on the row shows them again; the × button takes them away
      await snapshot(b.page, 'without');
      await b.page.click(`[data-testid=gap-row][data-gap="${gap}"] td`);
      await b.page.waitForFunction(
        (n) => document.querySelector('[data-testid=viewer]').dataset.ghosts === String(n),
        others.length,
      );
      await waitForChange(b.page, 'without');
      await b.page.click('[data-testid=gap-deselect]');
      await b.page.waitForFunction(() => document.querySelector('[data-testid=viewer]').dataset.ghosts === '0');
      expect(await shown(b.page)).toMatchObject({ legendHidden: true, chartLines: 0 });

      // another candidate chosen: it is the fill now, drawn as one; auto's choice becomes an alternative
      await b.page.click(`[data-testid=gap-row][data-gap="${gap}"] td`);
      const pick = others[others.length - 1];
      await afterRequest(b.page, () => b.page.selectOption('[data-testid=gap-choose]', pick));
      await b.page.waitForFunction(
        ([gap, pick]) => window.gapless.state.filled.report.gaps[gap].method === pick,
        [gap, pick],
      );
      await b.page.waitForFunction(
        (method) => document.querySelector(`[data-testid=alt-legend][data-method="${method}"]`),
        gaps.method,
      );
      const chosen = await shown(b.page);
      expect(chosen.legend.map((l) => l.method)).toEqual(gaps.all.filter((m) => m !== pick));
      expect(chosen.ghosts).toBe(gaps.all.length - 1);

      // rejected: nothing is written, every candidate is an alternative
      await afterRequest(b.page, () => b.page.click('[data-testid=gap-reject]'));
      await b.page.waitForFunction(
        (n) => document.querySelectorAll('[data-testid=alt-legend]').length === n,
        gaps.all.length,
      );
      expect((await shown(b.page)).ghostMethods).toEqual(gaps.all);

      // outside the gap's frames there is no ghost (the candidates fill the gap only)
      await b.page.keyboard.press('Home');
      await b.page.waitForFunction(() => document.querySelector('[data-testid=viewer]').dataset.ghosts === '0');
      expect((await shown(b.page)).legend).toHaveLength(gaps.all.length);
      expect(b.errors).toEqual([]);
      expect(await b.page.evaluate(() => window.__csp)).toEqual([]);
      const origin = new URL(server.url).origin;
      expect(b.requests.filter((u) => !u.startsWith(origin) && !/^(data|blob):/.test(u))).toEqual([]);
    } finally {
      await b.close();
    }
  });
});
