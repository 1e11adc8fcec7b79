#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan), generates their
# seed corpora and runs each for a bounded time. Exits non-zero on any
# crash, leak, sanitizer report or timeout found.
# Usage: scripts/fuzz.sh [seconds-per-target (default 60)]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
build=build-fuzz

CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCENTRIST_FUZZ=ON -DCENTRIST_BUILD_TESTS=OFF -DCENTRIST_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" -j "$(nproc)"

corpus="$build/corpus"
rm -rf "$corpus"
"$build/tests/fuzz/make_fuzz_seeds" "$corpus/image" "$corpus/model"
status=0
for target in "$build"/tests/fuzz/fuzz_*; do
  [ -x "$target" ] || continue
  name=$(basename "$target")
  dir="$corpus/${name#fuzz_}"
  [ "$name" = fuzz_model_load ] && dir="$corpus/model"
  mkdir -p "$dir" "$build/artifacts/$name"
  echo "== $name for ${seconds}s (corpus $dir) =="
  if ! "$target" -max_total_time="$seconds" -rss_limit_mb=4096 -timeout=20 -max_len=262144 \
       -artifact_prefix="$build/artifacts/$name/" -print_final_stats=1 "$dir" 2>"$build/$name.log"; then
    echo "$name FAILED: see $build/$name.log and $build/artifacts/$name/" >&2
    tail -40 "$build/$name.log" >&2
    status=1
  fi
  grep -E "^stat::number_of_executed_units|^Done" "$build/$name.log" || true
done
exit $status
