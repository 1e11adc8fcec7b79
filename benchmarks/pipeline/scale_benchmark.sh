#!/usr/bin/env bash
# The scale benchmark: an augmented 15-scene (scale_dataset: crops, flips
# and scale jitter of the originals, written to a scratch folder outside the
# repository and deleted afterwards) at several numbers of training images;
# wall time and peak resident memory (/usr/bin/time, "Maximum resident set
# size") of each `centrist` stage on it, for the exact HIK SVM and for
# hik-linear. Writes <out>/scale.csv (run,n,seconds,peak_kb), <out>/scale.md
# (the table) and <out>/scale.png (log-log chart, scale_chart); the output
# of a stage that fails goes to <out>/logs/.
#
#   benchmarks/pipeline/scale_benchmark.sh [build-dir] [out-dir]
#       default build-dir: build; out-dir: benchmarks/results/scale
#
# Environment: SCALE_NS ("1500 5000 20000 60000"), SCALE_SVM_MAX (largest n
# trained with the exact HIK SVM, default 5000: its Gram matrix of 2n
# samples with the mirror images is 16n^2 bytes and SMO grows faster than
# n^2), SCALE_TEST (test images predicted, default 1500), SCALE_TMP
# (scratch folder, default $TMPDIR or /tmp), CENTRIST_SCENE15 (the originals).
# Stages: describe (statistics of every training image), codebook (K = 200
# from 200 images per class, as train's 3000-image cap), encode (every
# training image), train (whole pipeline, held-out scoring off), predict
# (SCALE_TEST augmented images of other originals).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${1:-$root/build}
out=${2:-$root/benchmarks/results/scale}
ns=${SCALE_NS:-1500 5000 20000 60000}
svm_max=${SCALE_SVM_MAX:-5000}
n_test=${SCALE_TEST:-1500}
scene15=${CENTRIST_SCENE15:-$root/../shared/datasets/scene15}
tmp=$(mktemp -d "${SCALE_TMP:-${TMPDIR:-/tmp}}/centrist-scale.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
centrist=$build/tools/centrist
gen=$build/benchmarks/pipeline/scale_dataset
chart=$build/benchmarks/pipeline/scale_chart
for p in "$centrist" "$gen" "$chart"; do
  [ -x "$p" ] || { echo "scale_benchmark: $p is not built (cmake --build $build --target centrist scale_dataset scale_chart)" >&2; exit 1; }
done
mkdir -p "$out/logs"
csv=$out/scale.csv
echo "run,n,seconds,peak_kb" > "$csv"

# measure <run> <n> <command...>: one row of the CSV, the output in logs/.
measure() {
  local run=$1 n=$2
  shift 2
  local log="$tmp/logs/$(sed 's/[ ()]/_/g' <<<"$run")-$n.log"
  mkdir -p "$tmp/logs"
  if ! /usr/bin/time -f "%e %M" -o "$tmp/time" "$@" > "$log" 2>&1; then
    cp "$log" "$out/logs/"
    echo "scale_benchmark: $run at n = $n failed (see $out/logs/$(basename "$log"))" >&2
    return 0
  fi
  read -r seconds kb < "$tmp/time"
  echo "$run,$n,$seconds,$kb" >> "$csv"
  printf '%-24s n=%-6s %8.1f s %8.0f MB\n' "$run" "$n" "$seconds" "$((kb / 1024))"
}

"$gen" --source "$scene15" --out "$tmp/test" --count "$n_test" --seed 2 --from-split test > /dev/null
for n in $ns; do
  data=$tmp/train-$n
  "$gen" --source "$scene15" --out "$data" --count "$n" --seed 1 --from-split train > /dev/null
  measure "describe" "$n" "$centrist" describe -q --data "$data"
  # 200 images per class (train's 3000-image cap), fewer when a class has no more.
  per_class=$(( n / 15 - 1 < 200 ? n / 15 - 1 : 200 ))
  measure "codebook" "$n" "$centrist" codebook -q --data "$data" --train-per-class "$per_class" --out "$tmp/words.cnt"
  measure "encode" "$n" "$centrist" encode -q --codebook "$tmp/words.cnt" --data "$data" --out "$tmp/f.cfeat"
  rm -f "$tmp/f.cfeat"
  for classifier in hik-linear hik-svm; do
    if [ "$classifier" = hik-svm ] && [ "$n" -gt "$svm_max" ]; then continue; fi
    measure "train ($classifier)" "$n" "$centrist" train -q --data "$data" --classifier "$classifier" --out "$tmp/$classifier.cnt"
    measure "predict ($classifier)" "$n" "$centrist" predict -q --model "$tmp/$classifier.cnt" --format csv "$tmp/test"
  done
  rm -rf "$data"
done

{
  echo "| run | n | wall (s) | peak RSS (MB) |"
  echo "| --- | ---: | ---: | ---: |"
  tail -n +2 "$csv" | sort -t, -k1,1 -k2,2n | awk -F, '{ printf "| %s | %d | %.1f | %.0f |\n", $1, $2, $3, $4 / 1024 }'
} > "$out/scale.md"
"$chart" "$csv" "$out/scale.png" "centrist scale benchmark: $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //'), $(nproc) cores"
echo "wrote $out/scale.{csv,md,png}"
