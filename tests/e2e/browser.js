// Shared by the e2e tests: Debian's Chromium through playwright-core, with a
// fresh profile per launch and the flags that keep it off the network.
import { chromium } from 'playwright-core';
import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

export const CHROMIUM = process.env.GAPLESS_CHROMIUM || '/usr/bin/chromium';

export const ARGS = [
  '--no-sandbox',
  '--disable-gpu',
  '--enable-unsafe-swiftshader',
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
];

export function chromiumAvailable() {
  return existsSync(CHROMIUM);
}

// -> {context, page, requests, close()}; every request URL is recorded.
export async function launch({ serviceWorkers = 'allow', viewport = { width: 1280, height: 720 }, initScript } = {}) {
  const profile = mkdtempSync(join(tmpdir(), 'gapless-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    args: ARGS,
    viewport,
    acceptDownloads: true,
    serviceWorkers,
  });
  const requests = [];
  context.on('request', (r) => requests.push(r.url()));
  const errors = [];
  if (initScript) await context.addInitScript(initScript);
  const page = context.pages()[0] || (await context.newPage());
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(m.text());
  });
  return {
    context,
    page,
    requests,
    errors,
    async close() {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

// Polls canvasCoverage until more than `min` pixels are drawn (a frame is
// drawn on the next animation frame, later on a loaded machine). -> the
// last coverage, whether or not it got there.
export async function waitForCoverage(page, min, selector = '[data-testid=viewer]', timeout = 15000) {
  const end = Date.now() + timeout;
  for (;;) {
    const cov = await canvasCoverage(page, selector);
    if (cov.differ > min || Date.now() > end) return cov;
    await page.waitForTimeout(100);
  }
}

// Fraction of the canvas's pixels that differ from its background colour
// (read back through a 2D canvas; the WebGL context keeps its buffer).
export async function canvasCoverage(page, selector = '[data-testid=viewer]') {
  return page.evaluate((sel) => {
    const src = document.querySelector(sel);
    const c = document.createElement('canvas');
    c.width = src.width;
    c.height = src.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(src, 0, 0);
    const { data } = ctx.getImageData(0, 0, c.width, c.height);
    const bg = [data[0], data[1], data[2]];
    let differ = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (Math.abs(data[i] - bg[0]) + Math.abs(data[i + 1] - bg[1]) + Math.abs(data[i + 2] - bg[2]) > 30) differ++;
    }
    return { differ, total: data.length / 4, width: c.width, height: c.height };
  }, selector);
}

const STATUS = '[data-testid=status]';

export async function statusText(page) {
  return (await page.textContent(STATUS)).trim();
}

// A wait on the status text alone can be answered by the text the previous
// step left there (issue 11 item 13): the page numbers every open, fill and
// batch, and the status element says which request its text belongs to
// (data-request; 0 is the engine starting) and how far it got (data-state:
// busy, done, error or cancelled). Read statusRequest() before an action,
// then wait for a request after it.
export const FINISHED = ['done', 'error', 'cancelled'];

// The request the status shows now (0 before any open or fill).
export async function statusRequest(page) {
  return Number(await page.getAttribute(STATUS, 'data-request')) || 0;
}

// Waits until the status shows a request numbered above `after` in one of
// `states` (and, with `text`, a text matching it: a progress message of a
// busy fill). -> {request, state, text}
export async function waitForRequest(page, after, { states = FINISHED, text = null, timeout = 120000 } = {}) {
  const handle = await page.waitForFunction(
    ([after, states, source, flags]) => {
      const el = document.querySelector('[data-testid=status]');
      if (!el || !(Number(el.dataset.request) > after) || !states.includes(el.dataset.state)) return false;
      const t = el.textContent.trim();
      if (source !== null && !new RegExp(source, flags).test(t)) return false;
      return { request: Number(el.dataset.request), state: el.dataset.state, text: t };
    },
    [after, states, text ? text.source : null, text ? text.flags : ''],
    { timeout },
  );
  return handle.jsonValue();
}

// Runs `action` (which starts one open or fill) and waits for the request it
// started to finish. -> the status text.
export async function afterRequest(page, action, options = {}) {
  const before = await statusRequest(page);
  await action();
  return (await waitForRequest(page, before, options)).text;
}

// The engine has started (request 0 done) and nothing was opened yet.
export async function waitForReady(page, timeout = 120000) {
  await page.waitForFunction(
    () => {
      const el = document.querySelector('[data-testid=status]');
      return el && el.dataset.request === '0' && el.dataset.state === 'done' && /^Ready/.test(el.textContent.trim());
    },
    null,
    { timeout },
  );
  return statusText(page);
}

// The batch table's request (0 before any batch), and a wait for a batch
// after `after` to end. -> the table's data attributes.
export async function batchRequest(page) {
  return Number(await page.getAttribute('[data-testid=batch-table]', 'data-request')) || 0;
}

export async function waitForBatch(page, after, timeout = 170000) {
  await page.waitForFunction(
    (after) => {
      const t = document.querySelector('[data-testid=batch-table]');
      return Number(t.dataset.request) > after && ['done', 'cancelled', 'failed'].includes(t.dataset.state);
    },
    after,
    { timeout },
  );
  return page.$eval('[data-testid=batch-table]', (t) => ({ ...t.dataset }));
}

// Text only: for a page just loaded (nothing before it to be confused with).
// Anything after an action waits with waitForRequest / afterRequest.
export async function waitForStatus(page, regex, timeout = 120000) {
  await page.waitForFunction(
    ([source, flags]) =>
      new RegExp(source, flags).test(document.querySelector('[data-testid=status]').textContent.trim()),
    [regex.source, regex.flags],
    { timeout },
  );
  return statusText(page);
}

// The requests (URLs) that left `allowedOrigin`: an origin such as
// "http://127.0.0.1:8080", or 'file' for a page opened from the disk. data:
// and blob: URLs never leave the page.
export function foreignRequests(requests, allowedOrigin) {
  return requests.filter((u) => {
    if (u.startsWith('data:') || u.startsWith('blob:')) return false;
    if (allowedOrigin === 'file') return !u.startsWith('file:');
    return new URL(u).origin !== allowedOrigin;
  });
}
