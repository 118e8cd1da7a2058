// npm run build:wasm: configure with emcmake into build-wasm/, build both
// wasm outputs, copy them to web/generated/ where Vite picks them up.
import { spawnSync } from 'node:child_process';
import { copyFileSync, mkdirSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { repoRoot } from './data.mjs';

const buildDir = process.env.GAPLESS_WASM_BUILD_DIR || join(repoRoot, 'build-wasm');
const jobs = process.env.CMAKE_BUILD_PARALLEL_LEVEL || '2';

function run(cmd, args) {
  console.log(`$ ${cmd} ${args.join(' ')}`);
  const r = spawnSync(cmd, args, { cwd: repoRoot, stdio: 'inherit' });
  if (r.error) throw r.error;
  if (r.status !== 0) process.exit(r.status ?? 1);
}

run('emcmake', ['cmake', '-S', '.', '-B', buildDir, '-DCMAKE_BUILD_TYPE=Release']);
run('cmake', [
  '--build',
  buildDir,
  '--parallel',
  jobs,
  '--target',
  'wasm_gapless',
  'wasm_gapless_single',
  'wasm_gapless_debug',
]);

const out = join(repoRoot, 'web', 'generated');
mkdirSync(out, { recursive: true });
for (const f of ['gapless.mjs', 'gapless.wasm', 'gapless-single.mjs', 'gapless-debug.mjs', 'gapless-debug.wasm']) {
  copyFileSync(join(buildDir, 'wasm', f), join(out, f));
  console.log(`build:wasm: web/generated/${f} (${(statSync(join(out, f)).size / 1024).toFixed(1)} KiB)`);
}
