// Build step: puts the Example button's trial into web/generated/example/
// (git-ignored) when the real recordings are there; otherwise leaves an
// empty manifest so the page hides the button. Never copies into tracked
// files.
import { mkdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { BALANCE_MARKER, BALANCE_TRIAL, dataDir, deleteMarkerTail, repoRoot } from './data.mjs';

const out = join(repoRoot, 'web', 'generated', 'example');
rmSync(out, { recursive: true, force: true });
mkdirSync(out, { recursive: true });

const dir = dataDir();
const manifest = [];
if (!dir) {
  console.log('copy-example: no recordings ($GAPLESS_DATA or ../shared/data): the Example button is left out');
} else {
  const source = readFileSync(join(dir, BALANCE_TRIAL), 'utf8');
  const { text, frames, keep } = deleteMarkerTail(source, BALANCE_MARKER, 0.5);
  const file = `OneLegBalancing_${BALANCE_MARKER}_deleted_last_50pct.trc`;
  writeFileSync(join(out, file), text);
  manifest.push({
    file,
    name: file,
    description:
      `Federolf (2013) one-leg balance trial, 37 markers, ${frames} frames at 240 Hz, ` +
      `with ${BALANCE_MARKER} deleted from frame ${keep + 1} to the end`,
  });
  console.log(`copy-example: wrote web/generated/example/${file}`);
}
writeFileSync(join(out, 'examples.json'), JSON.stringify(manifest, null, 2) + '\n');
