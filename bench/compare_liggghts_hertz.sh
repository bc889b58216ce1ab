#!/usr/bin/env bash
# The Hertz-Mindlin cross-check: our engine in the peers' law (bench/hertz_crosscheck) and
# LIGGGHTS-PUBLIC 3.8 (../shared/peers/liggghts/in.D_compress) compress the peers' settled D packing
# (15 016 spheres) at 20 mm/s, at the same time step, from the same start, for TRAVEL_MM of head
# travel. Both record the head force every 5 um: the value at that step and its mean over the 5 um
# before it. The script sets the two records side by side at every 0.05 mm from 0.1 mm on and
# prints the differences and the largest, beside how far each code parts from itself: our runs with
# every sphere nudged by 1e-15 to 1e-12 m, and LIGGGHTS on 2 ranks against 1. The forces of the
# first 0.3 mm are carried by a few spheres under the head, and a trajectory that sensitive parts by
# several % from perturbations that small. LIGGGHTS runs on one core, ours on the other (the
# comparison is of forces, not of speed). Not a test: about 6 minutes for 0.3 mm on this machine.
#
# usage: bench/compare_liggghts_hertz.sh [BUILD_DIR] [TRAVEL_MM] [OUT_DIR]   (defaults: build 0.3, a temporary folder)
# needs: liggghts and mpirun (Debian 12: apt-get install liggghts openmpi-bin). OUT_DIR keeps the records and the table.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
travel_mm=${2:-0.3}
peers=$root/../shared/peers
ours=$build/bench/hertz_crosscheck
[[ -x $ours ]] || { echo "compare_liggghts_hertz: $ours not built (cmake --build $build --target hertz_crosscheck)" >&2; exit 2; }
[[ $travel_mm =~ ^[0-9]*\.?[0-9]+$ ]] || { echo "compare_liggghts_hertz: TRAVEL_MM '$travel_mm': a length in mm expected" >&2; exit 2; }
command -v liggghts > /dev/null && command -v mpirun > /dev/null ||
  { echo "compare_liggghts_hertz: liggghts or mpirun not installed (apt-get install liggghts openmpi-bin)" >&2; exit 2; }

record_steps=975   # 5 um at 20 mm/s and the peers' step of 2.5641e-7 s
# Our run again with every sphere moved by these lengths: 1e-15 m is some hundred units of the last
# place (two codes' rounding), 1e-12 m a ten-thousandth of the 10 nm the packing file gives the
# positions to. Neither changes a force by itself (1e-5 of an overlap of 0.1 um at most): how far
# such runs part is how far the trajectory amplifies what no measurement could tell apart.
nudges=(1e-15 1e-12 -1e-12)
steps=$(awk -v t="$travel_mm" 'BEGIN { printf "%d", t * 19500 / 0.1 + 0.5 }')
if [[ -n ${3:-} ]]; then out=$3; mkdir -p "$out"; keep_out=1; else out=$(mktemp -d); keep_out=0; fi
work=$(mktemp -d)
trap 'rm -rf "$work"; ((keep_out)) || rm -rf "$out"' EXIT
cp -r "$peers/liggghts" "$peers/data" "$work/"
mkdir "$work/results"

echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores; $(git -C "$root" rev-parse --short HEAD)"
echo "D packing, $travel_mm mm of head travel ($steps steps); LIGGGHTS on one core, ours on the other: once as is and once per nudge (${nudges[*]} m)"
# (-screen none crashes LIGGGHTS 3.8 at its first print: the screen goes to a file.)
(cd "$work" && OMP_NUM_THREADS=1 liggghts -in liggghts/in.D_compress -var nsteps "$steps" -var nrec "$record_steps" \
   -var out results/lig -log results/lig.log -screen results/lig.screen < /dev/null > /dev/null) &
liggghts_pid=$!
"$ours" "$peers/data/D_settled_particles.csv" "$travel_mm" "$record_steps" 1 > "$out/ours_fd.csv"
grep '^# [0-9]' "$out/ours_fd.csv" | sed 's/^# /ours: /'
nudged=()
for nudge in "${nudges[@]}"; do
  "$ours" "$peers/data/D_settled_particles.csv" "$travel_mm" "$record_steps" 1 "$nudge" > "$out/ours_nudged_${nudge}_fd.csv"
  nudged+=("$out/ours_nudged_${nudge}_fd.csv")
done
wait "$liggghts_pid" || { echo "compare_liggghts_hertz: LIGGGHTS failed; its screen:" >&2; tail -20 "$work/results/lig.screen" >&2; exit 1; }
grep '^Loop time' "$work/results/lig.log" | tail -1 | sed 's/^/LIGGGHTS: /'
# LIGGGHTS against itself: the same deck on 2 ranks sums its forces in another order.
(cd "$work" && OMP_NUM_THREADS=1 mpirun --allow-run-as-root -np 2 liggghts -in liggghts/in.D_compress -var nsteps "$steps" \
   -var nrec "$record_steps" -var out results/lig2 -log results/lig2.log -screen results/lig2.screen < /dev/null > /dev/null) ||
  { echo "compare_liggghts_hertz: LIGGGHTS on 2 ranks failed; its screen:" >&2; tail -20 "$work/results/lig2.screen" >&2; exit 1; }
# LIGGGHTS writes "disp_m force_N force_avg_N" per record: to the same columns as ours, mm and N.
to_csv() {
  awk 'BEGIN { print "displacement_mm,force_N,force_avg_interval_N" } !/^#/ && NF == 3 { printf "%.4f,%.9g,%.9g\n", $1 * 1e3, $2, $3 }' "$1"
}
to_csv "$work/results/lig_fd.txt" > "$out/liggghts_fd.csv"
to_csv "$work/results/lig2_fd.txt" > "$out/liggghts_2ranks_fd.csv"

# At every 0.05 mm from 0.1 mm on: both forces (the mean over the 5 um before the mark, and the
# value at it) and their difference relative to LIGGGHTS's; beside it, how far each code parts from
# itself: LIGGGHTS on 2 ranks against 1, and our nudged runs against ours (the largest). A
# difference within those is the trajectory's, not the laws'.
awk -F, -v travel="$travel_mm" '
  FNR == 1 { file++; next }
  /^#/ { next }
  {
    key = sprintf("%.4f", $1)
    if (file == 1) { l[key] = $2; la[key] = $3 } else if (file == 2) { o[key] = $2; oa[key] = $3 }
    else if (file == 3) { self[key] = la[key] != 0 ? ($3 - la[key]) / la[key] : 0 }
    else { d = ($3 - oa[key]) / oa[key]; if (d < 0) d = -d; if (d > spread[key]) spread[key] = d }
  }
  END {
    printf "%-7s %11s %11s %8s %10s %12s %11s %11s %8s\n", "u_mm", "LIGGGHTS_N", "ours_N", "diff", "LIGG_2rk", "ours_nudged", "LIGG_at_N", "ours_at_N", "diff"
    for (u = 0.1; u <= travel + 1e-9; u += 0.05) {
      key = sprintf("%.4f", u)
      if (!(key in o) || !(key in l)) { printf "%-7s missing in a record\n", key; missing = 1; continue }
      da = (oa[key] - la[key]) / la[key]; d = (o[key] - l[key]) / l[key]
      printf "%-7s %11.5g %11.5g %+7.2f%% %+9.2f%% %11.2f%% %11.5g %11.5g %+7.2f%%\n", key, la[key], oa[key], 100 * da, 100 * self[key], 100 * spread[key], l[key], o[key], 100 * d
      if (da < 0) da = -da; if (d < 0) d = -d
      if (da > worst_avg) { worst_avg = da; at_avg = key }; if (d > worst) { worst = d; at = key }
      if (spread[key] > worst_spread) worst_spread = spread[key]
      s = self[key] < 0 ? -self[key] : self[key]; if (s > worst_self) worst_self = s
      beyond += da > (s > spread[key] ? s : spread[key])
      marks++
    }
    printf "largest difference from LIGGGHTS: %.2f%% at %s mm (mean over the 5 um before the mark), %.2f%% at %s mm (at the mark)\n",
           100 * worst_avg, at_avg, 100 * worst, at
    printf "each code against itself: LIGGGHTS on 2 ranks parts from 1 rank by up to %.2f%%, our nudged runs from ours by up to %.2f%%\n",
           100 * worst_self, 100 * worst_spread
    printf "the difference from LIGGGHTS exceeds both codes'"'"' own parting at %d of %d marks\n", beyond, marks
    exit missing
  }' "$out/liggghts_fd.csv" "$out/ours_fd.csv" "$out/liggghts_2ranks_fd.csv" "${nudged[@]}" | tee "$out/comparison.txt"
