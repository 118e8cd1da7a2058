#!/usr/bin/env bash
# The speed benchmark, native and WebAssembly (Node 20 and Chromium) in one run:
# builds what it needs, prints one markdown table and writes docs/speed.md.
# Options go to bench/web/run-speed.mjs (--no-build, --cases 1,2, --runs-scale 0.5, --no-doc).
set -euo pipefail
cd "$(dirname "$0")/.."
exec node bench/web/run-speed.mjs "$@"
