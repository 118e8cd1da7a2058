// A busy port (issue 11 item 12): scripts/start.sh checks it before any
// build and says so in one line naming PORT; serve.mjs says the same in one
// line instead of a Node stack trace. Real processes, real sockets.
import { spawnSync } from 'node:child_process';
import {
  chmodSync,
  copyFileSync,
  existsSync,
  mkdirSync,
  mkdtempSync,
  readFileSync,
  rmSync,
  writeFileSync,
} from 'node:fs';
import { createServer } from 'node:net';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { repoRoot } from '../../scripts/web/data.mjs';

const node = process.execPath;
const work = mkdtempSync(join(tmpdir(), 'gapless-port-'));
let busy; // a server holding a port on 127.0.0.1, as another program would
let busyPort;

const listen = (port = 0) =>
  new Promise((ok, fail) => {
    const s = createServer();
    s.once('error', fail);
    s.listen(port, '127.0.0.1', () => ok(s));
  });

beforeAll(async () => {
  busy = await listen();
  busyPort = busy.address().port;
});

afterAll(async () => {
  await new Promise((ok) => busy.close(ok));
  rmSync(work, { recursive: true, force: true });
});

const run = (cmd, args, env = {}) =>
  spawnSync(cmd, args, { cwd: repoRoot, env: { ...process.env, ...env }, encoding: 'utf8', timeout: 30000 });

const lines = (text) => text.split('\n').filter((l) => l.trim());

describe('scripts/web/check-port.mjs', () => {
  const script = join(repoRoot, 'scripts', 'web', 'check-port.mjs');

  it('a busy port: exit 1 and one line naming the port and how to pick another', () => {
    const r = run(node, [script], { PORT: String(busyPort) });
    expect(r.status).toBe(1);
    expect(r.stdout).toBe('');
    expect(lines(r.stderr)).toHaveLength(1);
    const m = new RegExp(
      `^start: port ${busyPort} is already in use; run with PORT=(\\d+) bash scripts/start\\.sh$`,
    ).exec(r.stderr.trim());
    expect(m, r.stderr).toBeTruthy();
    expect(Number(m[1])).not.toBe(busyPort);
  });

  it('the port it suggests is free', async () => {
    const r = run(node, [script], { PORT: String(busyPort) });
    const suggested = Number(/PORT=(\d+)/.exec(r.stderr)[1]);
    const s = await listen(suggested); // throws if it were busy
    await new Promise((ok) => s.close(ok));
  });

  it('a free port: exit 0, silent', async () => {
    const s = await listen();
    const free = s.address().port;
    await new Promise((ok) => s.close(ok));
    const r = run(node, [script], { PORT: String(free) });
    expect(r.status).toBe(0);
    expect(r.stdout + r.stderr).toBe('');
  });

  it('PORT that is not a port: exit 1, one line', () => {
    for (const value of ['abc', '70000', '-1', '80.5']) {
      const r = run(node, [script], { PORT: value });
      expect(r.status, value).toBe(1);
      expect(lines(r.stderr), value).toEqual([
        `start: PORT must be a whole number from 1 to 65535 (got '${value}'); e.g. PORT=8081 bash scripts/start.sh`,
      ]);
    }
  });
});

describe('scripts/web/serve.mjs', () => {
  it('a busy port: exit 1 and one line, no stack trace', () => {
    const dist = join(work, 'dist');
    mkdirSync(dist, { recursive: true });
    writeFileSync(join(dist, 'index.html'), '<!doctype html><title>x</title>');
    const r = run(node, [join(repoRoot, 'scripts', 'web', 'serve.mjs')], {
      PORT: String(busyPort),
      GAPLESS_DIST: dist,
    });
    expect(r.status).toBe(1);
    expect(r.stdout).toBe('');
    expect(lines(r.stderr)).toHaveLength(1);
    expect(r.stderr.trim()).toMatch(
      new RegExp(`^serve: port ${busyPort} is already in use; run with PORT=\\d+ npm run serve$`),
    );
    expect(r.stderr).not.toMatch(/EADDRINUSE|\n\s+at /);
    // start.sh runs it with its own name to suggest
    const fromStart = run(node, [join(repoRoot, 'scripts', 'web', 'serve.mjs')], {
      PORT: String(busyPort),
      GAPLESS_DIST: dist,
      GAPLESS_SERVE_COMMAND: 'bash scripts/start.sh',
    });
    expect(fromStart.status).toBe(1);
    expect(fromStart.stderr.trim()).toMatch(
      new RegExp(`^serve: port ${busyPort} is already in use; run with PORT=\\d+ bash scripts/start\\.sh$`),
    );
  });
});

describe('scripts/start.sh', () => {
  // start.sh copied into a scratch tree with a setup.sh that does nothing
  // and cmake/npm stubs that record being called: the port check must stop
  // it before any of them.
  it('a busy port stops it before any build, with one line naming PORT', () => {
    const tree = join(work, 'tree');
    const bin = join(work, 'bin');
    mkdirSync(join(tree, 'scripts', 'web'), { recursive: true });
    mkdirSync(bin, { recursive: true });
    copyFileSync(join(repoRoot, 'scripts', 'start.sh'), join(tree, 'scripts', 'start.sh'));
    if (existsSync(join(repoRoot, 'scripts', 'web', 'check-port.mjs')))
      copyFileSync(join(repoRoot, 'scripts', 'web', 'check-port.mjs'), join(tree, 'scripts', 'web', 'check-port.mjs'));
    writeFileSync(join(tree, 'scripts', 'setup.sh'), '#!/usr/bin/env bash\nexit 0\n');
    writeFileSync(join(tree, 'package.json'), '{}\n');
    const called = join(work, 'called.txt');
    for (const tool of ['cmake', 'npm', 'emcmake']) {
      writeFileSync(join(bin, tool), `#!/bin/sh\necho "${tool} $*" >> '${called}'\nexit 0\n`);
      chmodSync(join(bin, tool), 0o755);
    }
    const r = run('bash', [join(tree, 'scripts', 'start.sh')], {
      PORT: String(busyPort),
      PATH: `${bin}:${process.env.PATH}`,
    });
    expect(existsSync(called) ? readFileSync(called, 'utf8') : '').toBe('');
    expect(r.status).toBe(1);
    expect(lines(r.stdout + r.stderr)).toEqual([
      expect.stringMatching(
        new RegExp(`^start: port ${busyPort} is already in use; run with PORT=\\d+ bash scripts/start\\.sh$`),
      ),
    ]);
  });
});
