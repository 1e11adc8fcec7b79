#!/usr/bin/env bash
# 2 MPI ranks x 1 thread against 1 process x 1 thread, side by side in one
# run: `centrist encode` (describe + encode + gather on rank 0, from its
# "encoded ... in X s" line) and the k-means iterations of `centrist
# codebook` (its "iteration N: ..., X s" lines, as rank 0 sees them: the
# assignment step of its block, the label exchange and the update).
#
#   bash benchmarks/mpi/mpi_scaling.sh [build/tools/centrist] [DATA] [REPEATS]
#
# DATA defaults to ../shared/datasets/scene15. Encode takes 40 images per
# class (--limit 40, 600 images) and then every image; the codebook the training images of one
# 100-per-class split (1500 images, the experiment's codebook stage). Runs
# alternate 1 rank and 2 ranks REPEATS times (default 2); the fastest of
# each is kept. Prints a Markdown table with the CPU, ISA level and load.
# On a loaded machine the wall times cannot show the split (each process
# gets a share of the cores whatever the ranks), so the CPU seconds of each
# process (GNU time, user + system) are measured too: the busiest rank's
# against the single process is the speed-up that free cores would give,
# replicated work (start-up, k-means++ seeding, the centre update) included.
set -euo pipefail
centrist=${1:-build/tools/centrist}
data=${2:-../shared/datasets/scene15}
repeats=${3:-2}
[ -x "$centrist" ] || { echo "no centrist program at $centrist (build it first)"; exit 1; }
[ -d "$data" ] || { echo "no dataset at $data: skipped"; exit 0; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

load_before=$(cut -d' ' -f1-3 /proc/loadavg)
run() {  # ranks, then the command's arguments; output (stdout + stderr) to stdout, "cpu S" lines per process
  local ranks=$1
  shift
  local timed=(/usr/bin/time -f "\ncpu %U %S" "$centrist")  # on a line of its own, whatever the other rank printed
  if [ "$ranks" = 1 ]; then "${timed[@]}" "$@" 2>&1; else mpirun --oversubscribe -np "$ranks" "${timed[@]}" "$@" 2>&1; fi
}
busiest() { sed -n 's/^cpu \([0-9.]*\) \([0-9.]*\)$/\1 \2/p' | awk '{c = $1 + $2; if (c > m) m = c} END {printf "%.2f", m}'; }

"$centrist" codebook --data "$data" --train-per-class 100 --out "$tmp/words.cnt" -q
min() { sort -g | head -1; }
declare -A encode encode_all first mean encode_cpu codebook_cpu
for r in $(seq "$repeats"); do
  for ranks in 1 2; do
    run "$ranks" encode --codebook "$tmp/words.cnt" --data "$data" --limit 40 --threads 1 -q --out "$tmp/f$ranks.cfeat" > "$tmp/enc$ranks"
    encode[$ranks]+="$(sed -n 's/.* in \([0-9.]*\) s (.*/\1/p' "$tmp/enc$ranks") "
    encode_cpu[$ranks]+="$(busiest < "$tmp/enc$ranks") "
    run "$ranks" encode --codebook "$tmp/words.cnt" --data "$data" --threads 1 -q --out "$tmp/all$ranks.cfeat" > "$tmp/encall$ranks"
    encode_all[$ranks]+="$(sed -n 's/.* in \([0-9.]*\) s (.*/\1/p' "$tmp/encall$ranks") "
    run "$ranks" codebook --data "$data" --train-per-class 100 --threads 1 --out "$tmp/w$ranks.cnt" > "$tmp/log$ranks"
    codebook_cpu[$ranks]+="$(busiest < "$tmp/log$ranks") "
    it=$(sed -n 's/.*iteration *\([0-9]*\): .*, \([0-9.]*\) s$/\1 \2/p' "$tmp/log$ranks")
    first[$ranks]+="$(echo "$it" | awk '$1 == 1 {print $2}') "
    mean[$ranks]+="$(echo "$it" | awk '{s += $2; n++} END {printf "%.4f", s / n}') "
  done
  cmp -s "$tmp/f1.cfeat" "$tmp/f2.cfeat" || { echo "encode: 2 ranks wrote other bytes than 1"; exit 1; }
  cmp -s "$tmp/all1.cfeat" "$tmp/all2.cfeat" || { echo "encode (every image): 2 ranks wrote other bytes than 1"; exit 1; }
  cmp -s "$tmp/w1.cnt" "$tmp/w2.cnt" || { echo "codebook: 2 ranks wrote other bytes than 1"; exit 1; }
done

cpu=$(sed -n 's/^model name[^:]*: //p' /proc/cpuinfo | head -1)
isa=$("$centrist" --version | sed -n 's/^instruction set: //p')
echo "CPU: $cpu ($(nproc) cores), $isa; load average before: $load_before"
echo
echo "| stage | 1 rank x 1 thread (s) | 2 ranks x 1 thread (s) | speed-up |"
echo "| --- | --- | --- | --- |"
row() {
  local one two
  one=$(echo $2 | tr ' ' '\n' | min)
  two=$(echo $3 | tr ' ' '\n' | min)
  echo "| $1 | $one | $two | $(awk -v a="$one" -v b="$two" 'BEGIN {printf "%.2fx", a / b}') |"
}
row "encode, 600 images (describe + encode + gather)" "${encode[1]}" "${encode[2]}"
row "encode, every image ($(sed -n 's/^encoded \([0-9]*\) images.*/\1/p' "$tmp/encall1"); describe + encode + gather)" "${encode_all[1]}" "${encode_all[2]}"
row "k-means iteration 1 (every distance), K = 200" "${first[1]}" "${first[2]}"
row "k-means iteration, mean of all" "${mean[1]}" "${mean[2]}"
row "encode: CPU s of the busiest process" "${encode_cpu[1]}" "${encode_cpu[2]}"
row "codebook (sample + seeding + k-means): CPU s of the busiest process" "${codebook_cpu[1]}" "${codebook_cpu[2]}"
echo
echo "Outputs byte-identical between 1 and 2 ranks. Load average after: $(cut -d' ' -f1-3 /proc/loadavg)"

# MPI_Init without a starter (why tools/mpi initialises MPI only under mpirun / srun).
if command -v mpicxx > /dev/null && command -v hyperfine > /dev/null; then
  mpicxx -O2 "$(dirname "$0")/singleton_init.cpp" -o "$tmp/singleton"
  echo
  hyperfine -N -w 2 -r 10 --export-markdown "$tmp/init.md" "$tmp/singleton" "env INIT=1 $tmp/singleton" > /dev/null
  sed "s|$tmp/||g" "$tmp/init.md"
fi
