// Speed of the page's worker in headless Chromium: dist/ served on
// 127.0.0.1 by scripts/web/serve.mjs, the inputs fed to the page's own
// worker client (window.gapless.client: open once, then repeated fills, as
// the Fill button does). Reports per fill the core's time (timings.fillMs,
// the span bench_speed times natively), the worker's request time
// (reply.fillMs: fill + write + copies, what the page shows as data-fill-ms)
// and the page's round trip; and the worker's wasm heap after the case.
//
// The server root is a temporary folder of symlinks to dist/ and to the
// inputs (nothing is copied into the repository). Only the worker chunk is a
// copy, with a prologue that keeps the wasm instance's exported Memory on
// `self.__gaplessMemory` so its byteLength can be read from the worker.
//
//   node bench/web/bench-browser.mjs [--cases 1,2,3] [--case3 F.csv] [--dist DIR]
//                                    [--wasm F.wasm] [--runs-scale X] [--out F.json]
import { mkdirSync, mkdtempSync, readdirSync, readFileSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { startServer } from '../../scripts/web/serve.mjs';
import { dataDir, repoRoot } from '../../scripts/web/data.mjs';
import { launch, waitForStatus } from '../../tests/e2e/browser.js';
import { CASES, caseBytes, median, parseArgs, scaledRuns } from './cases.mjs';

const MEMORY_HOOK = `// bench-browser.mjs: expose the wasm Memory for the heap measurement.
(() => {
  const keep = (result) => {
    const exports = (result.instance || result).exports || {};
    const memory = Object.values(exports).find((v) => v instanceof WebAssembly.Memory);
    if (memory) self.__gaplessMemory = memory;
    return result;
  };
  const streaming = WebAssembly.instantiateStreaming;
  if (streaming) WebAssembly.instantiateStreaming = (...a) => streaming.apply(WebAssembly, a).then(keep);
  const plain = WebAssembly.instantiate;
  WebAssembly.instantiate = (...a) => plain.apply(WebAssembly, a).then(keep);
})();
`;

// `wasm`: serve this file in place of dist's gapless-*.wasm (same glue, e.g.
// a -msimd128 build of the same sources; the caller checks the glue matches).
// The page's glue is minified against its own wasm's import and export
// names: a swapped-in module must have exactly the same ones.
function checkSameInterface(dist, wasm) {
  const own = readdirSync(join(dist, 'assets')).find((f) => /^gapless-.*\.wasm$/.test(f));
  const names = (file) => {
    const m = new WebAssembly.Module(readFileSync(file));
    const list = (xs) => xs.map((x) => `${x.module ?? ''}.${x.name}:${x.kind}`).join(',');
    return `${list(WebAssembly.Module.imports(m))} | ${list(WebAssembly.Module.exports(m))}`;
  };
  if (names(join(dist, 'assets', own)) !== names(wasm))
    throw new Error(`bench-browser: ${wasm} does not match the imports/exports of dist's ${own}: build both from the same sources`);
}

function serveRoot(dist, inputs, wasm = null) {
  if (wasm) checkSameInterface(dist, wasm);
  const root = mkdtempSync(join(tmpdir(), 'gapless-bench-web-'));
  for (const entry of readdirSync(dist)) {
    if (entry === 'assets') continue;
    symlinkSync(join(dist, entry), join(root, entry));
  }
  mkdirSync(join(root, 'assets'));
  let hooked = 0;
  for (const entry of readdirSync(join(dist, 'assets'))) {
    if (/^worker-.*\.js$/.test(entry)) {
      writeFileSync(join(root, 'assets', entry), MEMORY_HOOK + readFileSync(join(dist, 'assets', entry), 'utf8'));
      hooked++;
    } else {
      const swap = wasm && /^gapless-.*\.wasm$/.test(entry);
      symlinkSync(swap ? resolve(wasm) : join(dist, 'assets', entry), join(root, 'assets', entry));
    }
  }
  if (hooked !== 1) throw new Error(`bench-browser: expected one assets/worker-*.js in ${dist}, found ${hooked}`);
  mkdirSync(join(root, 'bench-data'));
  for (const [name, target] of Object.entries(inputs)) symlinkSync(target, join(root, 'bench-data', name));
  return root;
}

export async function benchBrowser({ cases = ['1', '2', '3'], case3 = null, dist = null, wasm = null, runsScale = 1 } = {}) {
  const distDir = resolve(dist || join(repoRoot, 'dist'));
  const selected = CASES.filter((x) => cases.includes(x.case));
  // Case 1 is made at run time (a marker blanked); it goes to the temp root.
  const made = mkdtempSync(join(tmpdir(), 'gapless-bench-inputs-'));
  const inputs = {};
  for (const c of selected) {
    if (c.case === '1') {
      inputs[c.file] = join(made, c.file);
      writeFileSync(inputs[c.file], caseBytes(c));
    } else if (c.case === '2') {
      inputs[c.file] = join(dataDir(), 'kineticstoolkit', 'sprintbasket.c3d');
    } else {
      if (!case3) throw new Error('bench-browser: case 3 needs --case3 F.csv (gapless_bench_speed make-case3)');
      inputs[c.file] = resolve(case3);
    }
  }
  const root = serveRoot(distDir, inputs, wasm);
  // No gzip: the inputs are large and the transfer is not what is timed.
  const server = await startServer({ root, prefix: '/bench/', gzip: false });
  const browser = await launch({ serviceWorkers: 'block' });
  const version = browser.context.browser()?.version?.() ?? null;
  const rows = [];
  try {
    const { page } = browser;
    await page.goto(server.url);
    await waitForStatus(page, /^Ready/, 60000).catch(async (e) => {
      const status = await page.textContent('[data-testid=status]').catch(() => '?');
      throw new Error(
        `bench-browser: the page did not get ready (${e.message}); status "${status?.trim()}"; page errors: ${browser.errors.join(' | ') || 'none'}`,
      );
    });
    for (const c of selected) {
      // A fresh worker per case (the page's Cancel: terminate + respawn), so
      // its heap is this case's alone.
      const workerStarted = page.waitForEvent('worker');
      const opened = await page.evaluate(
        async ({ url, name }) => {
          const client = window.gapless.client;
          client.cancel();
          await client.ready;
          const bytes = new Uint8Array(await (await fetch(url)).arrayBuffer());
          const t0 = performance.now();
          const reply = await client.open(name, bytes);
          return {
            openMs: performance.now() - t0,
            frames: reply.trial.numFrames,
            markers: reply.trial.markers.length,
            bytes: bytes.length,
          };
        },
        { url: `bench-data/${c.file}`, name: c.file },
      );
      const worker = await workerStarted;
      for (const m of c.methods) {
        const runs = scaledRuns(m.runs, runsScale);
        const r = await page.evaluate(
          async ({ options, runs, warmup }) => {
            const client = window.gapless.client;
            let firstMs = null;
            for (let i = 0; i < warmup; i++) firstMs ??= (await client.fill(options)).timings.fillMs;
            const core = [];
            const request = [];
            const roundTrip = [];
            let last;
            for (let i = 0; i < runs; i++) {
              const t0 = performance.now();
              last = await client.fill(options);
              roundTrip.push(performance.now() - t0);
              core.push(last.timings.fillMs);
              request.push(last.fillMs);
            }
            const gaps = last.report.gaps;
            return {
              firstMs: firstMs ?? core[0],
              core,
              request,
              roundTrip,
              gaps: gaps.length,
              gappedMarkers: new Set(gaps.map((g) => g.marker)).size,
              filled: last.report.filledCount,
            };
          },
          { options: m.options, runs, warmup: m.warmup },
        );
        const heapBytes = await worker.evaluate(() => self.__gaplessMemory?.buffer.byteLength ?? null);
        rows.push({
          id: m.id,
          case: c.case,
          method: m.method,
          frames: opened.frames,
          markers: opened.markers,
          gappedMarkers: r.gappedMarkers,
          gaps: r.gaps,
          filled: r.filled,
          runs,
          medianMs: median(r.core),
          minMs: Math.min(...r.core),
          firstMs: r.firstMs,
          warmup: m.warmup,
          workerMedianMs: median(r.request),
          roundTripMedianMs: median(r.roundTrip),
          openMs: opened.openMs,
          heapBytes,
          samples: r.core,
        });
        console.error(
          `bench-browser: ${m.id} ${median(r.core).toFixed(1)} ms core, ${median(r.request).toFixed(1)} ms worker request (${runs} runs)`,
        );
      }
    }
    if (browser.errors.length) console.error(`bench-browser: page errors: ${browser.errors.join(' | ')}`);
  } finally {
    await browser.close();
    await server.close();
    rmSync(root, { recursive: true, force: true });
    rmSync(made, { recursive: true, force: true });
  }
  return { chromium: version, rows };
}

if (process.argv[1] && import.meta.url === pathToFileURL(process.argv[1]).href) {
  const args = parseArgs(process.argv.slice(2));
  const result = await benchBrowser(args);
  const json = JSON.stringify(result, null, 2) + '\n';
  if (args.out) writeFileSync(args.out, json);
  else process.stdout.write(json);
}
