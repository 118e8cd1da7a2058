// After the single-file build: dist-single/gapless.html must stand alone
// (no src/href to another file), and say how big it is.
import { readFileSync, readdirSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { repoRoot } from './data.mjs';

const dir = join(repoRoot, 'dist-single');
const files = readdirSync(dir);
if (files.length !== 1 || files[0] !== 'gapless.html') {
  console.error(`check-single: expected only gapless.html in dist-single/, found ${files.join(', ')}`);
  process.exit(1);
}
const html = readFileSync(join(dir, 'gapless.html'), 'utf8');
const refs = [...html.matchAll(/\s(?:src|href)="([^"]*)"/g)]
  .map((m) => m[1])
  .filter((u) => !u.startsWith('data:') && !u.startsWith('#'));
if (refs.length) {
  console.error(`check-single: gapless.html still references ${refs.join(', ')}`);
  process.exit(1);
}
const size = statSync(join(dir, 'gapless.html')).size;
console.log(`check-single: dist-single/gapless.html is self-contained, ${(size / 1024).toFixed(0)} KiB`);
