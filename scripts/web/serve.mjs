// A tiny static server for dist/ on 127.0.0.1 (no dependencies). Used by
// `npm run serve` and by the e2e tests, which mount it under a sub-path too.
// Compresses text and wasm with gzip when the client accepts it (as an
// intranet web server would) and counts the bytes it sends.
import { createServer } from 'node:http';
import { existsSync } from 'node:fs';
import { readFile, stat } from 'node:fs/promises';
import { extname, join, normalize, resolve, sep } from 'node:path';
import { gzipSync } from 'node:zlib';
import { fileURLToPath } from 'node:url';
import { repoRoot } from './data.mjs';
import { DEFAULT_PORT, badPortMessage, parsePort, portMessage } from './check-port.mjs';

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.wasm': 'application/wasm',
  '.json': 'application/json; charset=utf-8',
  '.svg': 'image/svg+xml',
  '.png': 'image/png',
  '.ico': 'image/x-icon',
  '.trc': 'text/plain; charset=utf-8',
  '.csv': 'text/csv; charset=utf-8',
  '.webmanifest': 'application/manifest+json',
};
const COMPRESSIBLE = new Set(['.html', '.js', '.mjs', '.css', '.wasm', '.json', '.svg', '.trc', '.csv']);

// -> {url, port, close(), log: [{path, status, bytes, encoding}]}
export async function startServer({
  root = join(repoRoot, 'dist'),
  prefix = '/',
  host = '127.0.0.1',
  port = 0,
  gzip = true,
} = {}) {
  const base = prefix.endsWith('/') ? prefix : `${prefix}/`;
  const rootDir = resolve(root);
  const gzCache = new Map();
  const log = [];
  const server = createServer(async (req, res) => {
    const entry = { path: req.url, status: 0, bytes: 0, encoding: 'identity' };
    log.push(entry);
    const send = (status, body, headers = {}) => {
      entry.status = status;
      entry.bytes = body ? body.length : 0;
      res.writeHead(status, { 'Content-Length': entry.bytes, ...headers });
      res.end(req.method === 'HEAD' ? undefined : body);
    };
    try {
      if (req.method !== 'GET' && req.method !== 'HEAD') return send(405, Buffer.from('method not allowed'));
      const url = new URL(req.url, 'http://x');
      let path = decodeURIComponent(url.pathname);
      if (path === base.slice(0, -1)) return send(301, null, { Location: base });
      if (!path.startsWith(base)) return send(404, Buffer.from('not found'));
      path = path.slice(base.length);
      if (path === '' || path.endsWith('/')) path += 'index.html';
      const file = normalize(join(rootDir, path));
      if (file !== rootDir && !file.startsWith(rootDir + sep)) return send(403, Buffer.from('forbidden'));
      const info = await stat(file).catch(() => null);
      if (!info || !info.isFile()) return send(404, Buffer.from('not found'));
      const ext = extname(file).toLowerCase();
      let body = await readFile(file);
      const headers = {
        'Content-Type': TYPES[ext] || 'application/octet-stream',
        'Cache-Control': /\/assets\//.test(file) ? 'public, max-age=31536000, immutable' : 'no-cache',
        'X-Content-Type-Options': 'nosniff',
      };
      if (gzip && COMPRESSIBLE.has(ext) && /\bgzip\b/.test(req.headers['accept-encoding'] || '')) {
        const key = `${file}:${info.mtimeMs}`;
        if (!gzCache.has(key)) gzCache.set(key, gzipSync(body, { level: 9 }));
        body = gzCache.get(key);
        headers['Content-Encoding'] = 'gzip';
        headers.Vary = 'Accept-Encoding';
        entry.encoding = 'gzip';
      }
      send(200, body, headers);
    } catch (err) {
      send(500, Buffer.from(String(err && err.message)));
    }
  });
  await new Promise((ok, fail) => {
    server.once('error', fail);
    server.listen(port, host, ok);
  });
  const actual = server.address().port;
  return {
    url: `http://${host}:${actual}${base}`,
    port: actual,
    log,
    close: () => new Promise((ok) => server.close(ok)),
  };
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  // What to suggest running instead (start.sh says its own name).
  const command = process.env.GAPLESS_SERVE_COMMAND || 'npm run serve';
  const raw = process.env.PORT || String(DEFAULT_PORT);
  const port = parsePort(raw);
  if (port === null) {
    console.error(badPortMessage('serve', raw, command));
    process.exit(1);
  }
  const root = process.env.GAPLESS_DIST || join(repoRoot, 'dist');
  if (!existsSync(join(root, 'index.html'))) {
    console.error(`serve: ${root}/index.html is missing; build first: npm run build:wasm && npm run build`);
    process.exit(1);
  }
  let s;
  try {
    s = await startServer({ root, port, prefix: process.env.GAPLESS_PREFIX || '/' });
  } catch (e) {
    // A busy port (or one this user may not open) is one line, not a stack trace.
    if (!e || !e.code) throw e;
    console.error(await portMessage('serve', port, e.code, command));
    process.exit(1);
  }
  console.log(`Gapless is served at ${s.url}  (dist: ${root}; Ctrl+C to stop)`);
}
