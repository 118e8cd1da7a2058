// dist-single/gapless.html: one self-contained file for a PC with no
// server. file:// refuses module workers and fetches, so: the wasm is
// embedded in the glue (SINGLE_FILE build), the worker is a classic script
// started from a blob URL, and script + CSS are inlined into the HTML.
import { defineConfig } from 'vite';
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { singleFile, swapModules } from './vite-plugins.js';

const root = dirname(fileURLToPath(import.meta.url));
const swaps = {
  'wasm-module.js': 'wasm-module-single.js',
  'worker-factory.js': 'worker-factory-single.js',
  'examples.js': 'examples-single.js',
};

export default defineConfig({
  root,
  base: './',
  mode: 'single',
  publicDir: false,
  build: {
    outDir: resolve(root, '../dist-single'),
    emptyOutDir: true,
    assetsInlineLimit: () => true,
    cssCodeSplit: false,
    modulePreload: false,
    target: 'es2022',
    chunkSizeWarningLimit: 4000,
    reportCompressedSize: false,
    rollupOptions: { output: { inlineDynamicImports: true } },
  },
  worker: { format: 'iife', plugins: () => [swapModules(swaps)] },
  plugins: [swapModules(swaps), singleFile({ iconPath: resolve(root, '../public/icon.svg') })],
});
