// Shared by the e2e test files (Vitest only: browser.js is what the scripts
// and benchmarks use too): the built page served for a file's tests, the
// real recordings and the native CLI when they are there, a page opened and
// ready, a file opened, a fill, what the wasm module itself says (in Node),
// and the init script that records CSP violations and long tasks.
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync, readdirSync, statSync } from 'node:fs';
import { extname, join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { afterAll, beforeAll, it } from 'vitest';
import { startServer } from '../../scripts/web/serve.mjs';
import { cliPath, dataDir, repoRoot } from '../../scripts/web/data.mjs';
import { createEngine } from '../../web/src/worker/engine.js';
import { afterRequest, chromiumAvailable, launch, waitForReady } from './browser.js';

// The built page and its single-file build; $GAPLESS_DIST and
// $GAPLESS_DIST_SINGLE (the folders) test other builds of them (one
// person's build beside others' in the same checkout).
export const DIST = process.env.GAPLESS_DIST || join(repoRoot, 'dist');
export const SINGLE = join(process.env.GAPLESS_DIST_SINGLE || join(repoRoot, 'dist-single'), 'gapless.html');

// PCA R2 without self-validation (the page's pca-r2, Self-validate off),
// spelled for the CLI.
export const PCA_R2 = ['--method', 'pca', '--strategy', 'r2', '--no-validate'];

// The real recordings ($GAPLESS_DATA or ../shared/data). -> {data (null
// without them), withData (it, or it.skip without them)}; says what it skips.
export function recordings(who, what = 'the tests on real recordings') {
  const data = dataDir();
  if (!data) console.warn(`${who}: SKIPPING ${what}: set GAPLESS_DATA or provide ../shared/data`);
  return { data, withData: data ? it : it.skip };
}

// The native CLI ($GAPLESS_CLI or build/cli/gapless), or null, said once.
export function nativeCli(who, what = 'CLI comparisons are skipped') {
  const cli = cliPath();
  if (!cli) console.warn(`${who}: the native CLI is absent ($GAPLESS_CLI or build/cli/gapless): ${what}`);
  return cli;
}

// dist/ served on 127.0.0.1 under a sub-path, for the tests of the file that
// calls this (started before them, stopped after). -> {url, origin, log},
// filled in once started.
export function serveDist({ prefix = '/lab/gapless/' } = {}) {
  const served = { url: null, origin: null, log: null, server: null };
  beforeAll(async () => {
    if (!existsSync(join(DIST, 'index.html')))
      throw new Error('dist/ is missing: run `npm run build:wasm && npm run build` first');
    if (!chromiumAvailable()) throw new Error('/usr/bin/chromium is missing: apt-get install -y chromium');
    const server = await startServer({ root: DIST, prefix });
    Object.assign(served, { server, url: server.url, origin: new URL(server.url).origin, log: server.log });
  });
  afterAll(async () => served.server?.close());
  return served;
}

// A fresh Chromium (browser.js launch, with its `options`) on `url`, once
// the engine has started. -> launch()'s handle; close() it.
export async function openPage(url, options, readyTimeout) {
  const b = await launch(options);
  try {
    await b.page.goto(url);
    await waitForReady(b.page, readyTimeout);
  } catch (e) {
    await b.close();
    throw e;
  }
  return b;
}

// Picks a file with the page's file input and waits for the open it starts
// (its request, never text the step before left). `source`: a path (the
// file as it is on disk, not read here), or, with `content` (text or
// bytes), the file's name. -> the status text.
export function openFile(page, source, content) {
  const files =
    content === undefined
      ? source
      : {
          name: source,
          mimeType: 'application/octet-stream',
          buffer: Buffer.isBuffer(content) ? content : Buffer.from(content),
        };
  return afterRequest(page, () => page.setInputFiles('[data-testid=file-input]', files));
}

// The method in the selector; with `validate` (true or false), the
// Self-validate checkbox too (the parameters box is opened to reach it).
export async function chooseMethod(page, method, { validate } = {}) {
  await page.selectOption('[data-testid=method-select]', method);
  if (validate === undefined) return;
  if (!(await page.$eval('#params-box', (box) => box.open))) await page.click('#params-box summary');
  await page.setChecked('#p-validate', validate);
}

// Clicks Fill (after chooseMethod, with `method`) and waits for that fill.
// -> the status text.
export async function fill(page, method, choice) {
  if (method) await chooseMethod(page, method, choice);
  return afterRequest(page, () => page.click('[data-testid=fill-button]'));
}

// The native CLI's fill of `input` into `<input>.cli-out<its extension>`
// (the input's format); exit 0 is all filled, 3 some gaps left. -> {text, ms}
export function cliFill(cli, input, args = []) {
  const out = `${input}.cli-out${extname(input)}`;
  const t0 = performance.now();
  const r = spawnSync(cli, ['fill', input, '-o', out, ...args], { stdio: 'pipe' });
  const ms = performance.now() - t0;
  if (r.status !== 0 && r.status !== 3) throw new Error(`gapless fill failed (${r.status}): ${r.stderr}`);
  return { text: readFileSync(out, 'utf8'), ms };
}

// Every TRC, CSV and C3D under `dir`, sorted by path.
export function dataFiles(dir) {
  const out = [];
  const walk = (d) => {
    for (const entry of readdirSync(d, { withFileTypes: true })) {
      const p = join(d, entry.name);
      if (entry.isDirectory()) walk(p);
      else if (/\.(trc|csv|c3d)$/i.test(entry.name)) out.push(p);
    }
  };
  walk(dir);
  return out.sort();
}

// The same, smallest first.
export const dataFilesBySize = (dir) => dataFiles(dir).sort((a, b) => statSync(a).size - statSync(b).size);

// The wasm module the page ships (web/generated), run in Node: what the core
// itself says, to check that the page says it.
let engine = null;
export async function moduleEngine() {
  if (!engine) {
    const generated = join(repoRoot, 'web', 'generated');
    const { default: createGapless } = await import(pathToFileURL(join(generated, 'gapless.mjs')).href);
    const module = await createGapless({ wasmBinary: readFileSync(join(generated, 'gapless.wasm')) });
    engine = createEngine(module);
  }
  return engine;
}

// The core's message for a file it cannot read.
export async function coreReadError(bytes) {
  const e = await moduleEngine();
  try {
    e.open(new Uint8Array(bytes));
  } catch (err) {
    return err.message;
  }
  throw new Error('the core opened it');
}

// An init script: CSP violations into window.__csp, main-thread long tasks
// into window.__longTasks ([{start, duration}], null where unsupported).
export const watchPage = () => {
  window.__csp = [];
  document.addEventListener('securitypolicyviolation', (e) =>
    window.__csp.push(`${e.violatedDirective} ${e.blockedURI}`),
  );
  window.__longTasks = [];
  try {
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) window.__longTasks.push({ start: e.startTime, duration: e.duration });
    }).observe({ type: 'longtask', buffered: true });
  } catch (e) {
    window.__longTasks = null;
  }
};
