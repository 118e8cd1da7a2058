// Is $PORT (default 8080) free on 127.0.0.1, where serve.mjs listens?
// scripts/start.sh runs this before any build, so a busy port is said in one
// line at once rather than as a Node stack trace after minutes of building:
//   start: port 8080 is already in use; run with PORT=8081 bash scripts/start.sh
// Exit 0 (silent) when the port can be used, 1 otherwise. serve.mjs uses the
// same wording for a port that became busy meanwhile. No dependencies: the
// start.sh test runs it from a scratch copy.
import { createServer } from 'node:net';
import { resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

export const DEFAULT_PORT = 8080;
export const HOST = '127.0.0.1';

// The port number in `value` (a string from the environment), or null.
export function parsePort(value) {
  const s = String(value ?? '').trim();
  if (!/^\d+$/.test(s)) return null;
  const n = Number(s);
  return n >= 1 && n <= 65535 ? n : null;
}

// Resolves to null when `port` can be listened on at `host`, else to the
// error's code ('EADDRINUSE', 'EACCES', ...).
export function tryListen(port, host = HOST) {
  return new Promise((ok) => {
    const server = createServer();
    server.once('error', (e) => ok(e.code || 'EUNKNOWN'));
    server.listen({ port, host, exclusive: true }, () => server.close(() => ok(null)));
  });
}

// The first port after `port` that is free (at most 50 tried), or null.
export async function nextFreePort(port, host = HOST) {
  for (let p = port + 1; p <= Math.min(65535, port + 50); p++) if ((await tryListen(p, host)) === null) return p;
  return null;
}

// One line saying why a listen on `port` failed with `code`, and what to run
// instead (`command`: 'bash scripts/start.sh', 'npm run serve').
export async function portMessage(who, port, code, command, host = HOST) {
  const free = code === 'EADDRINUSE' || code === 'EACCES' ? await nextFreePort(port, host) : null;
  const instead = `run with PORT=${free ?? 'another port'} ${command}`;
  if (code === 'EADDRINUSE') return `${who}: port ${port} is already in use; ${instead}`;
  if (code === 'EACCES') return `${who}: port ${port} needs more privileges than this user has; ${instead}`;
  if (code === 'EADDRNOTAVAIL') return `${who}: ${host} is not an address of this machine (port ${port})`;
  return `${who}: cannot listen on ${host}:${port} (${code}); ${instead}`;
}

export function badPortMessage(who, value, command) {
  return `${who}: PORT must be a whole number from 1 to 65535 (got '${value}'); e.g. PORT=8081 ${command}`;
}

// -> null when PORT is usable, else the line to print.
export async function checkPort({ env = process.env, who = 'start', command = 'bash scripts/start.sh' } = {}) {
  const raw = env.PORT === undefined || env.PORT === '' ? String(DEFAULT_PORT) : env.PORT;
  const port = parsePort(raw);
  if (port === null) return badPortMessage(who, raw, command);
  const code = await tryListen(port);
  return code ? portMessage(who, port, code, command) : null;
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const problem = await checkPort();
  if (problem) {
    console.error(problem);
    process.exit(1);
  }
}
