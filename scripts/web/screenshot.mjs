// Dev helper: serve dist/, open a trial, fill it, save a screenshot.
//   node scripts/web/screenshot.mjs FILE [OUT.png] [--method linear] [--frame N]
import { readFileSync } from 'node:fs';
import { basename } from 'node:path';
import { startServer } from './serve.mjs';
import { afterRequest, launch, waitForReady } from '../../tests/e2e/browser.js';

const args = process.argv.slice(2);
const flag = (name) => {
  const i = args.indexOf(name);
  return i >= 0 ? args.splice(i, 2)[1] : undefined;
};
const method = flag('--method');
const frame = flag('--frame');
const [file, out = '/tmp/gapless.png'] = args;
const server = await startServer();
const b = await launch();
try {
  await b.page.goto(server.url);
  await waitForReady(b.page);
  const opened = await afterRequest(b.page, () =>
    b.page.setInputFiles('[data-testid=file-input]', {
      name: basename(file),
      mimeType: 'text/plain',
      buffer: readFileSync(file),
    }),
  );
  console.log(opened);
  await b.page.screenshot({ path: out.replace(/\.png$/, '-opened.png') });
  if (method) await b.page.selectOption('[data-testid=method-select]', method);
  console.log(await afterRequest(b.page, () => b.page.click('[data-testid=fill-button]')));
  if (frame)
    await b.page.evaluate(
      (f) =>
        window.gapless.viewer &&
        document.querySelector('#scrubber') &&
        ((document.querySelector('#scrubber').value = f),
        document.querySelector('#scrubber').dispatchEvent(new Event('input'))),
      frame,
    );
  await b.page.waitForTimeout(300);
  await b.page.screenshot({ path: out });
  console.log(`saved ${out}; upAxis ${await b.page.inputValue('#up-axis')}; errors: ${JSON.stringify(b.errors)}`);
} finally {
  await b.close();
  await server.close();
}
