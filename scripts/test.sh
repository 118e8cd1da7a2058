#!/usr/bin/env bash
# Runs every test: C++ (GoogleTest via ctest), the readers' fuzz targets, then
# the web build, Vitest and the Chromium end-to-end tests. Installs what it needs first.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
(cd build && ctest --output-on-failure -j"$(nproc)")

# Every reader under libFuzzer (ASan + UBSan), 30 s each, seeded with ../shared/data.
bash scripts/fuzz.sh --seconds 30

if [ -f package.json ]; then
  export GAPLESS_CLI="$PWD/build/cli/gapless"
  npm run build:wasm
  npm run build
  npm test
  npm run e2e
fi
echo "test: all passed"
