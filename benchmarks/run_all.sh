#!/usr/bin/env bash
# Builds and runs every side-by-side comparison program on the same data,
# once per instruction-set level this machine runs (CENTRIST_ISA=sse4,
# avx2, avx512: core/isa.hpp), then merges their rows into
# benchmarks/results/latest.md (one ratio table per level, with the machine
# and the command), benchmarks/results/latest.png (bar chart of the ratios)
# and the "Latest results" section of benchmarks/README.md.
#
#   benchmarks/run_all.sh [build-dir]        # default: build-bench (Release)
#
# Environment: CENTRIST_SCENE15 (dataset folder), CENTRIST_BENCH_JOBS (build
# parallelism, default 2), CENTRIST_BENCH_LEVELS (levels to run, default
# every level the CPU supports, e.g. "avx2 avx512"), CENTRIST_BENCH_NO_README=1
# (leave README.md alone).
# Programs without a target (not written yet, or their peer library is
# missing) are skipped with a message; a program that fails is reported and
# the others still run. Exit status: 1 if any program failed.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build-bench}
case $build in /*) ;; *) build=$PWD/$build ;; esac
jobs=${CENTRIST_BENCH_JOBS:-2}
results=$root/benchmarks/results

# Every comparison program of the suite (benchmarks/README.md), in run order;
# bench_pact* targets are found by name.
programs=(bench_describe_compare bench_kmeans_compare bench_assign bench_encode_compare bench_svm_compare)

if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
targets=$(ninja -C "$build" -t targets all | sed -e 's/:.*//')
while read -r t; do
  [ -n "$t" ] && programs+=("$t")
done < <(grep -E '^bench_pact[A-Za-z0-9_]*$' <<<"$targets" | sort -u)

present=()
for p in "${programs[@]}"; do
  if grep -qx "$p" <<<"$targets"; then
    present+=("$p")
  else
    echo "run_all: skipping $p: no such target (not written yet, or its peer library is missing)"
  fi
done
ninja -C "$build" -j "$jobs" bench_report
built=()
failed=()
for p in "${present[@]}"; do
  if ninja -C "$build" -j "$jobs" "$p" >"$build/run_all-build-$p.log" 2>&1; then
    built+=("$p")
  else
    echo "run_all: $p FAILED to build (see $build/run_all-build-$p.log)"
    failed+=("$p")
  fi
done

# The levels this CPU supports (what core::cpu_isa_level() finds).
flags=$(grep -m1 '^flags' /proc/cpuinfo 2>/dev/null || true)
has() { for f in "$@"; do grep -qw "$f" <<<"$flags" || return 1; done; }
default_levels="sse4"
has avx2 fma bmi1 bmi2 && default_levels="$default_levels avx2"
has avx2 fma bmi1 bmi2 avx512f avx512bw avx512cd avx512dq avx512vl && default_levels="$default_levels avx512"
read -r -a levels <<<"${CENTRIST_BENCH_LEVELS:-$default_levels}"

rm -rf "$results/json" "$results/logs"
for level in "${levels[@]}"; do
  mkdir -p "$results/json/$level" "$results/logs/$level"
  export CENTRIST_ISA=$level
  for p in "${built[@]}"; do
    exe=$(find "$build/benchmarks" -type f -name "$p" -perm -u+x | head -n 1)
    if [ -z "$exe" ]; then
      echo "run_all: skipping $p: target built but no executable found under $build/benchmarks"
      continue
    fi
    echo "== $p (CENTRIST_ISA=$level)"
    json=$results/json/$level/$p.json
    log=$results/logs/$level/$p.md
    status=0
    "$exe" --json "$json" >"$log" 2>&1 || status=$?
    if [ $status -ne 0 ] && grep -q 'unrecognized command-line flag: --json' "$log"; then
      # A plain Google Benchmark program (no --json rows): keep its own output.
      echo "run_all: $p does not follow the --json convention (Google Benchmark main): run for its log only, no rows"
      rm -f "$json"
      status=0
      "$exe" --benchmark_out="$results/logs/$level/$p.gbench.json" --benchmark_out_format=json \
        >"$log" 2>&1 || status=$?
    fi
    cat "$log"
    if [ $status -ne 0 ]; then
      echo "run_all: $p FAILED at $level (exit $status); its rows are left out"
      rm -f "$json"
      failed+=("$p ($level)")
    elif [ ! -e "$json" ] && [ ! -e "$results/logs/$level/$p.gbench.json" ]; then
      echo "run_all: $p wrote no --json file; no rows"
    fi
  done
done
unset CENTRIST_ISA

# Machine description and command, above the table.
preamble=$(mktemp)
trap 'rm -f "$preamble"' EXIT
compiler=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")
build_type=$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt")
native=$(sed -n 's/^CENTRIST_NATIVE:[A-Z]*=//p' "$build/CMakeCache.txt")
{
  echo "## Latest results"
  echo
  commit=$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)
  if [ -n "$(git -C "$root" status --porcelain --untracked-files=no -- . ':!benchmarks/results' ':!benchmarks/README.md' 2>/dev/null)" ]; then
    commit="$commit plus uncommitted changes"
  fi
  echo "Measured $(date -u '+%Y-%m-%d %H:%M UTC') at commit $commit"
  echo "with \`benchmarks/run_all.sh\` (every program at each level in one run, same data; ratio = ours / peer, below 1: ours faster)."
  echo
  cpu_model=$(lscpu | sed -n 's/^Model name: *//p' | head -n 1)
  cpu_family=$(lscpu | sed -n 's/^CPU family: *//p' | head -n 1)
  cpu_model_no=$(lscpu | sed -n 's/^Model: *//p' | head -n 1)
  echo "- CPU: ${cpu_model} (family ${cpu_family}, model ${cpu_model_no}), $(nproc) cores (lscpu), load average $(cut -d' ' -f1-3 /proc/loadavg) at the end of the run"
  echo "- Levels measured (CENTRIST_ISA): ${levels[*]}; this CPU supports: ${default_levels}"
  echo "- Compiler: $("${compiler:-c++}" --version | head -n 1); CMake build type ${build_type:-?}, -march=x86-64-v2, hot loops compiled for x86-64-v2/v3/v4 and dispatched at run time$([ "$native" = ON ] && echo ', CENTRIST_NATIVE=ON')"
  echo "- OpenCV $(pkg-config --modversion opencv4 2>/dev/null || echo '?'), oneTBB, $(uname -sr)"
  [ ${#failed[@]} -gt 0 ] && echo "- FAILED (no rows): ${failed[*]}"
  echo
} >"$preamble"

jsons=()
for f in "$results"/json/*/*.json; do
  [ -e "$f" ] && jsons+=("$f")
done
report=$(find "$build/benchmarks" -type f -name bench_report -perm -u+x | head -n 1)
"$report" --md "$results/latest.md" --png "$results/latest.png" --preamble "$preamble" "${jsons[@]}"

# Copy the table into README.md between its markers.
readme=$root/benchmarks/README.md
if [ "${CENTRIST_BENCH_NO_README:-0}" != 1 ] && grep -q '<!-- latest-results:begin -->' "$readme"; then
  tmp=$(mktemp)
  awk -v table="$results/latest.md" '
    /<!-- latest-results:begin -->/ { print; while ((getline line < table) > 0) print line; skip = 1; next }
    /<!-- latest-results:end -->/ { skip = 0 }
    !skip { print }
  ' "$readme" >"$tmp"
  mv "$tmp" "$readme"
  echo "run_all: updated the Latest results section of benchmarks/README.md"
fi

[ ${#failed[@]} -eq 0 ]
