#!/usr/bin/env bash
# Native (std::to_chars) and wasm (the portable formatters) print the same
# numbers: builds bench/number_agreement.cpp against a native and a wasm build
# of the core, runs both (the wasm one in Node) and compares the outputs.
#   bash bench/number-agreement.sh [NATIVE_BUILD_DIR] [WASM_BUILD_DIR]
# (defaults build/ and build-wasm/, after cmake --build ... --target gapless_core
# and npm run build:wasm).
set -euo pipefail
cd "$(dirname "$0")/.."
native=${1:-build}
wasm=${2:-build-wasm}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
inc=(-Icore/src -Icore/src/io -Icore/include)
g++ -std=c++17 -O2 "${inc[@]}" bench/number_agreement.cpp "$native/core/libgapless_core.a" -o "$out/native"
NODE_PATH=/usr/share/nodejs em++ -std=c++17 -O2 -I"$wasm/fast_float_include" "${inc[@]}" \
  bench/number_agreement.cpp "$wasm/core/libgapless_core.a" -fwasm-exceptions \
  -sENVIRONMENT=node -sALLOW_MEMORY_GROWTH=1 -sSINGLE_FILE=1 -o "$out/wasm.js"
"$out/native" >"$out/native.txt"
node "$out/wasm.js" >"$out/wasm.txt"
if cmp -s "$out/native.txt" "$out/wasm.txt"; then
  echo "number-agreement: native and wasm agree on $(wc -l <"$out/native.txt") values"
else
  echo "number-agreement: native and wasm DIFFER:" >&2
  diff "$out/native.txt" "$out/wasm.txt" | head -20 >&2
  exit 1
fi
