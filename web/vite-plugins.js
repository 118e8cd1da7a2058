// Build plugins for the two outputs (no third-party Vite plugins):
//  - serviceWorker(): writes dist/sw.js with the list of built files.
//  - swapModules(map): the single-file build's module replacements.
//  - singleFile(): inlines the entry script and CSS into one HTML file and
//    rewrites its CSP to hashes of exactly those inline blocks.
import { createHash } from 'node:crypto';
import { readFileSync, readdirSync, statSync, writeFileSync } from 'node:fs';
import { join, relative, resolve, dirname, basename } from 'node:path';

function walk(dir) {
  const out = [];
  for (const name of readdirSync(dir)) {
    const path = join(dir, name);
    if (statSync(path).isDirectory()) out.push(...walk(path));
    else out.push(path);
  }
  return out;
}

export function serviceWorker({ template, exclude = /\.(trc|csv|map)$/i } = {}) {
  let outDir;
  return {
    name: 'gapless-service-worker',
    apply: 'build',
    configResolved(config) {
      outDir = resolve(config.root, config.build.outDir);
    },
    writeBundle: {
      sequential: true,
      order: 'post',
      handler() {
        const files = walk(outDir)
          .map((p) => relative(outDir, p).split('\\').join('/'))
          .filter((p) => p !== 'sw.js' && !exclude.test(p))
          .sort();
        const hash = createHash('sha256');
        for (const f of files) hash.update(f).update(readFileSync(join(outDir, f)));
        const version = hash.digest('hex').slice(0, 12);
        const precache = ['./', ...files.map((f) => `./${f}`)];
        const source = readFileSync(template, 'utf8')
          .replaceAll('__PRECACHE__', JSON.stringify(precache))
          .replaceAll('__VERSION__', version);
        writeFileSync(join(outDir, 'sw.js'), source);
      },
    },
  };
}

// {'wasm-module.js': 'wasm-module-single.js', ...}: imports of a module by
// that file name resolve to the replacement in the same folder.
export function swapModules(map) {
  return {
    name: 'gapless-swap-modules',
    enforce: 'pre',
    async resolveId(source, importer) {
      const name = basename(source.split('?')[0]);
      if (!importer || !map[name] || source.includes('?')) return null;
      return resolve(dirname(importer), dirname(source), map[name]);
    },
  };
}

const sha256 = (text) => `'sha256-${createHash('sha256').update(text).digest('base64')}'`;

export function singleFile({ fileName = 'gapless.html', iconPath } = {}) {
  return {
    name: 'gapless-single-file',
    apply: 'build',
    enforce: 'post',
    generateBundle(_options, bundle) {
      const htmlKey = Object.keys(bundle).find((k) => k.endsWith('.html'));
      const html = bundle[htmlKey];
      let text = String(html.source);
      const scripts = [];
      const styles = [];
      for (const [key, item] of Object.entries(bundle)) {
        if (item.type === 'chunk' && item.isEntry) {
          const code = item.code.replace(/<\/script/gi, '<\\/script');
          scripts.push(code);
          const tag = new RegExp(
            `<script type="module"[^>]*src="[^"]*${item.fileName.replace(/[.$]/g, '\\$&')}"[^>]*></script>`,
          );
          if (!tag.test(text)) throw new Error(`single-file: script tag for ${item.fileName} not found`);
          text = text.replace(tag, () => `<script type="module">${code}</script>`);
          delete bundle[key];
        }
      }
      for (const [key, item] of Object.entries(bundle)) {
        if (item.type === 'asset' && key.endsWith('.css')) {
          const css = String(item.source);
          styles.push(css);
          const tag = new RegExp(
            `<link rel="stylesheet"[^>]*href="[^"]*${item.fileName.replace(/[.$]/g, '\\$&')}"[^>]*>`,
          );
          if (!tag.test(text)) throw new Error(`single-file: link tag for ${item.fileName} not found`);
          text = text.replace(tag, () => `<style>${css}</style>`);
          delete bundle[key];
        }
      }
      if (iconPath) {
        const svg = readFileSync(iconPath).toString('base64');
        text = text.replace(
          /<link rel="icon"[^>]*>/,
          `<link rel="icon" href="data:image/svg+xml;base64,${svg}" type="image/svg+xml" />`,
        );
      }
      const csp = [
        "default-src 'none'",
        `script-src ${scripts.map(sha256).join(' ')} 'wasm-unsafe-eval'`,
        'worker-src blob: data:',
        `style-src ${styles.map(sha256).join(' ')}`,
        'img-src data: blob:',
        'connect-src data: blob:',
        "base-uri 'none'",
        "form-action 'none'",
      ].join('; ');
      text = text.replace(
        /(<meta\s+http-equiv="Content-Security-Policy"\s+content=")[^"]*(")/,
        (_m, a, b) => a + csp + b,
      );
      const leftover = Object.keys(bundle).filter((k) => k !== htmlKey);
      if (leftover.length) throw new Error(`single-file: files left outside the HTML: ${leftover.join(', ')}`);
      html.source = text;
      html.fileName = fileName;
    },
  };
}
