#!/usr/bin/env bash
# Our throughput beside LIGGGHTS-PUBLIC 3.8 on the peers' settled D packing (15 016 spheres, the
# deck ../shared/peers/liggghts/in.D_compress), both for the same number of compression steps,
# interleaved round by round so the machine's drift falls on both alike. Prints each round and the
# best of each, the ratios per core and the machine. Not a test.
#
# usage: bench/compare_liggghts.sh [BUILD_DIR] [STEPS] [ROUNDS]     (defaults: build 3000 3)
# needs: liggghts and mpirun (Debian 12: apt-get install liggghts openmpi-bin); without them only
# our figures are printed.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
steps=${2:-3000}
rounds=${3:-3}
peers=$root/../shared/peers
bench=$build/bench/bench_compression
[[ -x $bench ]] || { echo "compare_liggghts: $bench not built (cmake --build $build --target bench_compression)" >&2; exit 2; }
[[ $steps =~ ^[0-9]+$ && $rounds =~ ^[0-9]+$ ]] || { echo "compare_liggghts: STEPS and ROUNDS: whole numbers expected" >&2; exit 2; }
have_liggghts=1
command -v liggghts > /dev/null && command -v mpirun > /dev/null || have_liggghts=0
((have_liggghts)) || echo "liggghts or mpirun not installed (apt-get install liggghts openmpi-bin): our figures only"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r "$peers/liggghts" "$peers/data" "$work/"
mkdir "$work/results"

echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores; $(git -C "$root" rev-parse --short HEAD)"
echo "D packing, $steps steps each, $rounds rounds"
# (-screen none crashes LIGGGHTS 3.8 at its first print: the screen goes to a file.)
# Particle-steps/s of LIGGGHTS's compression run: the second "Loop time" line (the first is run 0).
liggghts_rate() {
  awk '/^Loop time of/ { t = $4; n = $9; a = $12 } END { if (t > 0) printf "%.4g", a * n / t }' "$1"
}
declare -A best=()
keep_best() { awk -v a="${best[$1]:-0}" -v b="$2" 'BEGIN { exit !(b > a) }' && best[$1]=$2 || true; }
for ((r = 1; r <= rounds; ++r)); do
  ours=$("$bench" "$peers/data/D_settled_particles.csv" "$steps" 1,2,2a 1)
  o1=$(awk '/^threads 1:/ { print $5; exit }' <<< "$ours" | tr -d ,)
  o2=$(awk '/^threads 2:/ { print $5; exit }' <<< "$ours" | tr -d ,)
  o2a=$(awk '/^threads 2 adaptive:/ { print $6; exit }' <<< "$ours" | tr -d ,)
  keep_best ours1 "$o1"; keep_best ours2 "$o2"; keep_best ours2a "$o2a"
  line="round $r: ours 1 thread $o1, 2 threads $o2, 2 adaptive $o2a"
  if ((have_liggghts)); then
    (cd "$work" && OMP_NUM_THREADS=1 liggghts -in liggghts/in.D_compress -var nsteps "$steps" -var out results/l1 -log results/l1.log -screen results/l1.screen < /dev/null)
    (cd "$work" && OMP_NUM_THREADS=1 mpirun --allow-run-as-root --bind-to core -np 2 liggghts -in liggghts/in.D_compress -var nsteps "$steps" \
       -var out results/l2 -log results/l2.log -screen results/l2.screen < /dev/null > /dev/null)
    l1=$(liggghts_rate "$work/results/l1.log"); l2=$(liggghts_rate "$work/results/l2.log")
    keep_best lig1 "$l1"; keep_best lig2 "$l2"
    line+="; LIGGGHTS 1 rank $l1, 2 ranks $l2"
  fi
  echo "$line (particle-steps/s)"
done
echo "best: ours 1 thread ${best[ours1]}, 2 threads ${best[ours2]} (x$(awk -v a="${best[ours2]}" -v b="${best[ours1]}" 'BEGIN { printf "%.2f", a / b }') of 1), 2 adaptive ${best[ours2a]}"
if ((have_liggghts)); then
  echo "best: LIGGGHTS 1 rank ${best[lig1]}, 2 ranks ${best[lig2]}"
  awk -v o1="${best[ours1]}" -v o2="${best[ours2]}" -v l1="${best[lig1]}" -v l2="${best[lig2]}" \
    'BEGIN { printf "ours / LIGGGHTS: per core (1 against 1) x%.2f; 2 against 2 x%.2f\n", o1 / l1, o2 / l2 }'
fi
