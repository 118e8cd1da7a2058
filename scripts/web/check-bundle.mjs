// After the build: nothing shipped in dist/ or dist-single/ (the page, the
// worker, the Emscripten glue, the service worker, CSS, SVG, and the strings
// inside the .wasm) may run code from a string or reach another origin.
// Looks for eval, new Function / Function( constructor calls, the string
// forms of setTimeout/setInterval, beacons and sockets, and every absolute
// http(s):// URL. A URL is allowed only when it is listed in ALLOWED with the
// reason it is never fetched. Prints every finding; exits 1 on any that is
// not allowed.
import { readFileSync, readdirSync, statSync } from 'node:fs';
import { extname, join, relative, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { repoRoot } from './data.mjs';

// Code that runs a string, or sends data out.
export const CODE_PATTERNS = [
  // Any use of the name, so indirect (0, eval)(s) and window.eval too; not
  // the CSP keyword 'wasm-unsafe-eval'.
  { name: 'eval', re: /(?<![\w$-])eval(?![\w$-])/g },
  { name: 'new Function', re: /\bnew\s+Function\s*\(/g },
  { name: 'Function( constructor', re: /(?<![\w$.])Function\s*\(/g },
  { name: 'string setTimeout/setInterval', re: /\bset(?:Timeout|Interval)\s*\(\s*["'`]/g },
  { name: 'sendBeacon', re: /\bsendBeacon\s*\(/g },
  { name: 'WebSocket', re: /\bnew\s+WebSocket\s*\(/g },
  { name: 'EventSource', re: /\bnew\s+EventSource\s*\(/g },
];

const URL_RE = /\bhttps?:\/\/[^\s"'`<>()\\,;]+/g;

// Absolute URLs that may appear, each with why it is never fetched.
export const ALLOWED = [
  {
    re: /^http:\/\/www\.w3\.org\/(?:1999\/xhtml|2000\/svg|1998\/Math\/MathML|1999\/xlink|XML\/1998\/namespace|2000\/xmlns\/?)$/,
    reason: 'an XML namespace name passed to createElementNS / xmlns (an identifier, never requested)',
  },
];

// Files to scan as text, and binaries whose printable strings are scanned
// for URLs only. Data files (the example trial) are neither code nor markup.
const TEXT = new Set(['.js', '.mjs', '.cjs', '.html', '.htm', '.css', '.svg', '.json', '.webmanifest', '.txt']);
const BINARY = new Set(['.wasm']);

export function allowedUrl(url) {
  return ALLOWED.find((a) => a.re.test(url)) || null;
}

function lineOf(text, index) {
  let line = 1;
  for (let i = 0; i < index; i++) if (text.charCodeAt(i) === 10) line++;
  return line;
}

function excerpt(text, index, length) {
  const from = Math.max(0, index - 40);
  return text
    .slice(from, index + length + 40)
    .replace(/\s+/g, ' ')
    .trim();
}

// -> [{file, line, kind, match, excerpt, allowed (reason or null)}]
export function scanText(text, file = '<text>', { urlsOnly = false } = {}) {
  const findings = [];
  if (!urlsOnly) {
    for (const p of CODE_PATTERNS) {
      for (const m of text.matchAll(p.re)) {
        findings.push({
          file,
          line: lineOf(text, m.index),
          kind: p.name,
          match: m[0],
          excerpt: excerpt(text, m.index, m[0].length),
          allowed: null,
        });
      }
    }
  }
  for (const m of text.matchAll(URL_RE)) {
    const url = m[0].replace(/[.:]+$/, '');
    const ok = allowedUrl(url);
    findings.push({
      file,
      line: lineOf(text, m.index),
      kind: 'absolute URL',
      match: url,
      excerpt: excerpt(text, m.index, m[0].length),
      allowed: ok ? ok.reason : null,
    });
  }
  return findings;
}

// The printable runs (>= 6 chars) of a binary, joined by newlines.
export function printableStrings(bytes) {
  let out = '';
  let run = '';
  for (const b of bytes) {
    if (b >= 32 && b < 127) run += String.fromCharCode(b);
    else {
      if (run.length >= 6) out += `${run}\n`;
      run = '';
    }
  }
  if (run.length >= 6) out += run;
  return out;
}

function walk(dir) {
  if (!statSync(dir).isDirectory()) return [dir];
  const out = [];
  for (const name of readdirSync(dir).sort()) {
    const path = join(dir, name);
    if (statSync(path).isDirectory()) out.push(...walk(path));
    else out.push(path);
  }
  return out;
}

// Base64 data: URIs (the single-file page embeds the wasm and the icon):
// decoded and scanned too, as text or, for binaries, their strings.
const DATA_URI = /data:([\w/+.-]*)(?:;[\w-]+=[\w-]+)*;base64,([A-Za-z0-9+/]+={0,2})/g;

export function scanEmbedded(text, file) {
  const findings = [];
  const embedded = [];
  for (const m of text.matchAll(DATA_URI)) {
    if (m[2].length < 16) continue;
    const bytes = Buffer.from(m[2], 'base64');
    const mime = m[1] || 'application/octet-stream';
    const asText = /^(text\/|image\/svg|application\/(javascript|json|xml))/.test(mime);
    const where = `${file} (embedded ${mime}, ${bytes.length} B)`;
    embedded.push({ file: where, scanned: asText ? 'text' : 'strings' });
    findings.push(
      ...(asText
        ? scanText(bytes.toString('utf8'), where)
        : scanText(printableStrings(bytes), where, { urlsOnly: true })),
    );
  }
  return { embedded, findings };
}

// dirs: folders (walked) or single files.
// -> {files: [{file, scanned: 'text'|'strings'|'skipped'}], findings}
export function scanDirs(dirs, root = repoRoot) {
  const files = [];
  const findings = [];
  for (const dir of dirs) {
    for (const path of walk(dir)) {
      const file = relative(root, path);
      const ext = extname(path).toLowerCase();
      if (TEXT.has(ext)) {
        files.push({ file, scanned: 'text' });
        const text = readFileSync(path, 'utf8');
        findings.push(...scanText(text, file));
        const inner = scanEmbedded(text, file);
        files.push(...inner.embedded);
        findings.push(...inner.findings);
      } else if (BINARY.has(ext)) {
        files.push({ file, scanned: 'strings' });
        findings.push(...scanText(printableStrings(readFileSync(path)), file, { urlsOnly: true }));
      } else {
        files.push({ file, scanned: 'skipped' });
      }
    }
  }
  return { files, findings };
}

export function report({ files, findings }) {
  const lines = [];
  const bad = findings.filter((f) => !f.allowed);
  for (const f of files) lines.push(`check-bundle: ${f.scanned.padEnd(7)} ${f.file}`);
  for (const f of findings) {
    const verdict = f.allowed ? `allowed: ${f.allowed}` : 'NOT ALLOWED';
    lines.push(`check-bundle: ${f.file}:${f.line}: ${f.kind} ${JSON.stringify(f.match)} (${verdict})`);
    lines.push(`    … ${f.excerpt} …`);
  }
  lines.push(
    bad.length
      ? `check-bundle: FAILED: ${bad.length} finding(s) not allowed in ${files.length} files`
      : `check-bundle: ok: ${files.length} files, no eval/Function/string timers, no URL to another origin ` +
          `(${findings.length} allowed finding(s) listed above)`,
  );
  return { ok: bad.length === 0, text: lines.join('\n') };
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  // Plus the Emscripten glue as it was linked (bundled, minified, into the
  // worker above): the release and single-file builds, not the debug one.
  const dirs = ['dist', 'dist-single', 'web/generated/gapless.mjs', 'web/generated/gapless-single.mjs'].map((d) =>
    join(repoRoot, d),
  );
  const r = report(scanDirs(dirs));
  console.log(r.text);
  if (!r.ok) process.exit(1);
}
