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

export async function statusText(page) {
  return (await page.textContent('[data-testid=status]')).trim();
}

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
