#!/usr/bin/env bash
# Builds only the libFuzzer targets (clang, ASan + UBSan, no test suite, no
# CLI) in their own build folder, generates their seed corpora and runs each
# target for a bounded time. Exits non-zero on any crash, leak, sanitizer
# report, timeout or out-of-memory found, or when a target is missing.
#
# Usage: scripts/fuzz.sh [seconds-per-target (default 60)]
#   CENTRIST_FUZZ_BUILD  build folder (default build-fuzz; one configured with
#                        -DCENTRIST_FUZZ=ON already is reused as it is)
#   CENTRIST_FUZZ_JOBS   parallel compile jobs (default: nproc)
# Reproduce a crash: <build>/tests/fuzz/<target> <build>/artifacts/<target>/crash-*
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
build=${CENTRIST_FUZZ_BUILD:-build-fuzz}
jobs=${CENTRIST_FUZZ_JOBS:-$(nproc)}
targets=(fuzz_image fuzz_model_load)
launcher=()
if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

build_start=$(date +%s)
# A build folder already configured with CENTRIST_FUZZ=ON (CI's sanitizer
# build, which also builds the tests) is used as it is.
if ! grep -qs '^CENTRIST_FUZZ:BOOL=ON' "$build/CMakeCache.txt"; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCENTRIST_FUZZ=ON -DCENTRIST_BUILD_TESTS=OFF -DCENTRIST_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
fi
cmake --build "$build" -j "$jobs" --target "${targets[@]}" make_fuzz_seeds
echo "fuzz build: $(( $(date +%s) - build_start )) s"

corpus="$build/corpus"
rm -rf "$corpus"
"$build/tests/fuzz/make_fuzz_seeds" "$corpus/image" "$corpus/model_load"
status=0
for name in "${targets[@]}"; do
  target="$build/tests/fuzz/$name"
  if [ ! -x "$target" ]; then
    echo "$name FAILED: not built ($target)" >&2
    status=1
    continue
  fi
  dir="$corpus/${name#fuzz_}"
  mkdir -p "$dir" "$build/artifacts/$name"
  # Inputs that once crashed a target are kept as seeds (tests/fuzz/regressions/<target>).
  if [ -d "tests/fuzz/regressions/$name" ]; then cp tests/fuzz/regressions/"$name"/* "$dir"/ 2>/dev/null || true; fi
  echo "== $name for ${seconds}s (corpus $dir) =="
  if ! "$target" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=20 -max_len=262144 \
       -artifact_prefix="$build/artifacts/$name/" -print_final_stats=1 "$dir" 2>"$build/$name.log"; then
    echo "$name FAILED: see $build/$name.log and $build/artifacts/$name/" >&2
    tail -40 "$build/$name.log" >&2
    status=1
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|^Done" "$build/$name.log" || true
done
exit $status
