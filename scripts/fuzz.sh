#!/usr/bin/env bash
# Fuzzes every reader with libFuzzer (Debian clang; ASan + UBSan), seeded with
# the recordings of ../shared/data (or $GAPLESS_DATA) and fuzz/seeds/.
#   bash scripts/fuzz.sh                 30 s per reader (what the test command runs)
#   bash scripts/fuzz.sh --seconds 600
#   bash scripts/fuzz.sh --runs 1000000  a fixed number of executions per reader
#   --readers trc,csv   only these targets (trc csv qualisys motive c3d any)
#   --max-len N         largest input in bytes (default 16384; 65536 for c3d, any)
# Fails on any finding (crash, sanitizer report, broken invariant, timeout,
# memory over 2 GB); the reproducer is left in build-fuzz/.
set -euo pipefail
cd "$(dirname "$0")/.."
limit=(-max_total_time=30)
readers="trc csv qualisys motive c3d any"
text_len=16384
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) limit=(-max_total_time="$2"); shift 2 ;;
    --runs) limit=(-runs="$2"); shift 2 ;;
    --readers) readers="${2//,/ }"; shift 2 ;;
    --max-len) text_len="$2"; shift 2 ;;
    *) echo "fuzz: unknown argument $1" >&2; exit 2 ;;
  esac
done
data="${GAPLESS_DATA:-$PWD/../shared/data}"
CXX=clang++ cmake -S fuzz -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build-fuzz -j"$(nproc)" >/dev/null

# Text seeds are cut to their first 16 KB (a header and some rows: a larger
# input only slows every execution), C3D seeds to 64 KB (header, parameters
# and the first frames).
seeds() {  # seeds for one reader: files of its format (the 'any' target gets all)
  local reader=$1 dir=$2
  mkdir -p "$dir"
  local -a pats
  case "$reader" in
    trc) pats=('*.trc') ;;
    csv) pats=('*.csv' 'gait-raw.c3d') ;;
    qualisys) pats=('*.tsv') ;;
    motive) pats=('*.csv') ;;
    c3d) pats=('*.c3d') ;;
    any) pats=('*.trc' '*.csv' '*.tsv' '*.c3d') ;;
  esac
  for p in "${pats[@]}"; do
    for root in "$data" fuzz/seeds; do
      [ -d "$root" ] || continue
      while IFS= read -r -d '' f; do
        name="$dir/$(basename "$(dirname "$f")")_$(basename "$f")"
        case "$f" in
          *.c3d) head -c 65536 "$f" >"$name" ;;
          *) head -c "$text_len" "$f" >"$name" ;;
        esac
      done < <(find "$root" -type f -name "$p" -print0)
    done
  done
}

status=0
for reader in $readers; do
  corpus="build-fuzz/corpus-$reader"
  seed="build-fuzz/seed-$reader"
  rm -rf "$seed"
  seeds "$reader" "$seed"
  mkdir -p "$corpus"
  log="build-fuzz/fuzz-$reader.log"
  max_len=$text_len
  case "$reader" in c3d|any) max_len=65536 ;; esac
  if (cd build-fuzz && ./fuzz_"$reader" "${limit[@]}" -max_len=$max_len -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="artifact-$reader-" -print_final_stats=1 "corpus-$reader" "seed-$reader") \
      >"$log" 2>&1; then
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
    echo "fuzz: $reader ok ($runs executions, $(ls "$seed" | wc -l) seeds)"
  else
    echo "fuzz: $reader FOUND A PROBLEM; see $log and build-fuzz/artifact-$reader-*" >&2
    tail -30 "$log" >&2
    status=1
  fi
done
exit $status
