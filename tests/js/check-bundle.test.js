// The privacy check of the shipped files (scripts/web/check-bundle.mjs): what
// it catches, what it allows and why, and the real dist/ and dist-single/.
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { printableStrings, report, scanDirs, scanEmbedded, scanText } from '../../scripts/web/check-bundle.mjs';
import { repoRoot } from '../../scripts/web/data.mjs';

const kinds = (text) => scanText(text).map((f) => `${f.kind}${f.allowed ? ' (allowed)' : ''}`);

describe('scanText', () => {
  it('catches code from strings', () => {
    expect(kinds('x=eval("1+1")')).toEqual(['eval']);
    expect(kinds('(0, eval) (s); window.eval ("x")')).toEqual(['eval', 'eval']);
    expect(kinds("script-src 'self' 'wasm-unsafe-eval'")).toEqual([]);
    expect(kinds('const f = new Function("a", "return a")')).toEqual(['new Function', 'Function( constructor']);
    expect(kinds('const f = Function("return this")()')).toEqual(['Function( constructor']);
    expect(kinds('setTimeout("alert(1)", 10); setInterval(`tick()`, 5)')).toEqual([
      'string setTimeout/setInterval',
      'string setTimeout/setInterval',
    ]);
    expect(kinds('navigator.sendBeacon(u, d); new WebSocket(u)')).toEqual(['sendBeacon', 'WebSocket']);
  });

  it('does not flag names that merely contain the words', () => {
    expect(
      kinds(
        'function createNamedFunction(n,b){return function(){return b.apply(this,arguments)}} ' +
          'craftInvokerFunction(a); x.evaluate(1); setTimeout(() => 1, 0); medieval(2)',
      ),
    ).toEqual([]);
  });

  it('flags every absolute URL; only XML namespace names are allowed', () => {
    const findings = scanText(
      'document.createElementNS("http://www.w3.org/1999/xhtml","a"); fetch("https://cdn.example.com/x.js"); ' +
        "importScripts('http://127.0.0.1:9/w.js')",
    );
    expect(findings.map((f) => [f.match, !!f.allowed])).toEqual([
      ['http://www.w3.org/1999/xhtml', true],
      ['https://cdn.example.com/x.js', false],
      ['http://127.0.0.1:9/w.js', false],
    ]);
    expect(scanText('see https://www.w3.org/1999/xhtml/../evil')[0].allowed).toBeNull();
  });

  it('looks inside base64 data: URIs and the strings of binaries', () => {
    const js = Buffer.from('fetch("https://tracker.example/p")').toString('base64');
    const { findings } = scanEmbedded(`x="data:text/javascript;base64,${js}"`, 'page.html');
    expect(findings.map((f) => f.match)).toEqual(['https://tracker.example/p']);
    const wasm = Buffer.concat([
      Buffer.from([0, 97, 115, 109, 1]),
      Buffer.from('http://evil.example/a'),
      Buffer.from([0]),
    ]);
    expect(scanText(printableStrings(wasm), 'x.wasm', { urlsOnly: true })[0].match).toBe('http://evil.example/a');
  });
});

const built = existsSync(join(repoRoot, 'dist', 'index.html')) && existsSync(join(repoRoot, 'dist-single'));
if (!built)
  console.warn('check-bundle test: dist/ or dist-single/ missing (run npm run build): the real scan is skipped');

describe('the built page', () => {
  (built ? it : it.skip)('dist/ and dist-single/ (with the glue) pass: no eval, no Function, no foreign URL', () => {
    const result = scanDirs([join(repoRoot, 'dist'), join(repoRoot, 'dist-single')]);
    const scanned = result.files.filter((f) => f.scanned !== 'skipped').map((f) => f.file);
    // the worker bundle carries the Emscripten glue; the wasm is scanned for strings
    expect(scanned.some((f) => /^dist\/assets\/worker-.*\.js$/.test(f))).toBe(true);
    expect(scanned.some((f) => /\.wasm$/.test(f))).toBe(true);
    expect(scanned.some((f) => /gapless\.html \(embedded application\/octet-stream/.test(f))).toBe(true);
    const bad = result.findings.filter((f) => !f.allowed);
    expect(bad).toEqual([]);
    expect(report(result).ok).toBe(true);
    expect(result.findings.every((f) => f.kind === 'absolute URL')).toBe(true);
  });
});
