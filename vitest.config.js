// npm test: the JS modules and the built wasm module, in Node.
import { defineConfig } from 'vitest/config';

export default defineConfig({
  test: {
    include: ['tests/js/**/*.test.js'],
    environment: 'node',
    testTimeout: 120000,
    hookTimeout: 120000,
  },
});
