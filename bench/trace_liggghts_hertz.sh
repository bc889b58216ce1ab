#!/usr/bin/env bash
# Where our engine and LIGGGHTS part on the D packing, sphere by sphere. Both run the peers' deck
# (../shared/peers/liggghts/in.D_compress, our bench/hertz_crosscheck) for STEPS steps and write
# every sphere's position each EVERY steps; our run is repeated with every sphere nudged by 1e-15 m,
# some hundred units of the last place. For each written step the script prints the largest
# distance between LIGGGHTS's sphere and ours and how many spheres are more than 1e-12 m apart,
# beside the same for our nudged run against ours. When the two codes compute the same dynamics
# their distance starts at rounding and grows as the nudged run's does; a difference in a law or in
# a step's bookkeeping shows as a jump (as the shear of a pair that parted did, at step 29, before
# dem_system.cpp kept it as LIGGGHTS does). Not a test: about a minute for 20 000 steps.
#
# usage: bench/trace_liggghts_hertz.sh [BUILD_DIR] [STEPS] [EVERY]   (defaults: build 20000 500)
# needs: liggghts (Debian 12: apt-get install liggghts).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
steps=${2:-20000}
every=${3:-500}
peers=$root/../shared/peers
ours=$build/bench/hertz_crosscheck
[[ -x $ours ]] || { echo "trace_liggghts_hertz: $ours not built (cmake --build $build --target hertz_crosscheck)" >&2; exit 2; }
[[ $steps =~ ^[0-9]+$ && $every =~ ^[0-9]+$ && $every -ge 1 && $steps -ge $every ]] ||
  { echo "trace_liggghts_hertz: STEPS and EVERY: whole numbers, STEPS >= EVERY >= 1 expected" >&2; exit 2; }
command -v liggghts > /dev/null || { echo "trace_liggghts_hertz: liggghts not installed (apt-get install liggghts)" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r "$peers/liggghts" "$peers/data" "$work/"
mkdir "$work/results"
# The deck as the peers wrote it, with a dump of the positions to 17 digits before the compression.
sed "s|^print           \"PHASE_BEGIN compress\"|dump dtr all custom $every results/trace.dump id x y z\ndump_modify dtr sort id format \"%d %.17g %.17g %.17g\"\n&|" \
  "$peers/liggghts/in.D_compress" > "$work/liggghts/in.D_trace"
grep -q '^dump dtr' "$work/liggghts/in.D_trace" || { echo "trace_liggghts_hertz: the deck's PHASE_BEGIN line was not found" >&2; exit 1; }

echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores; $(git -C "$root" rev-parse --short HEAD)"
echo "D packing, $steps steps of 0.1 um of head travel, positions every $every steps; LIGGGHTS and ours side by side"
(cd "$work" && OMP_NUM_THREADS=1 liggghts -in liggghts/in.D_trace -var nsteps "$steps" -var nrec "$every" \
   -var out results/lig -log results/lig.log -screen results/lig.screen < /dev/null > /dev/null) &
liggghts_pid=$!
travel_mm=$(awk -v n="$steps" 'BEGIN { printf "%.9f", n * 0.1 / 19500 }')
"$ours" "$peers/data/D_settled_particles.csv" "$travel_mm" "$every" 1 0 "$every" "$work/ours.trace" > /dev/null
"$ours" "$peers/data/D_settled_particles.csv" "$travel_mm" "$every" 1 1e-15 "$every" "$work/nudged.trace" > /dev/null
wait "$liggghts_pid" || { echo "trace_liggghts_hertz: LIGGGHTS failed; its screen:" >&2; tail -20 "$work/results/lig.screen" >&2; exit 1; }

# LIGGGHTS's dump: "ITEM: TIMESTEP", the step, 7 lines of header, then "id x y z" sorted by id.
awk '/^ITEM: TIMESTEP/ { getline; print "STEP " $1; skip = 7; next } skip > 0 { skip--; next } { print $1, $2, $3, $4 }' \
  "$work/results/trace.dump" > "$work/liggghts.trace"
# Per step: the largest distance of a sphere from its counterpart, and how many are > 1e-12 m apart.
apart() {
  awk 'NR == FNR { if ($1 == "STEP") at = $2; else { x[at, $1] = $2; y[at, $1] = $3; z[at, $1] = $4 } next }
       $1 == "STEP" { if (step != "") print step, largest, count; step = $2; largest = 0; count = 0; next }
       (step, $1) in x { dx = $2 - x[step, $1]; dy = $3 - y[step, $1]; dz = $4 - z[step, $1]
                         d = sqrt(dx * dx + dy * dy + dz * dz); if (d > largest) largest = d; if (d > 1e-12) count++ }
       END { if (step != "") print step, largest, count }' "$1" "$2"
}
apart "$work/liggghts.trace" "$work/ours.trace" > "$work/vs_liggghts.txt"
apart "$work/ours.trace" "$work/nudged.trace" > "$work/vs_nudged.txt"
[[ -s $work/vs_liggghts.txt ]] || { echo "trace_liggghts_hertz: no step of ours matched one of LIGGGHTS's" >&2; exit 1; }
printf "%7s %9s   %-28s   %-28s\n" step travel_um "ours vs LIGGGHTS" "ours nudged 1e-15 m vs ours"
printf "%7s %9s   %12s %15s   %12s %15s\n" "" "" "largest (m)" "spheres >1e-12" "largest (m)" "spheres >1e-12"
join <(sort -k1,1 "$work/vs_liggghts.txt") <(sort -k1,1 "$work/vs_nudged.txt") | sort -n |
  awk '{ printf "%7d %9.2f   %12.3g %15d   %12.3g %15d\n", $1, $1 * 0.1 / 19.5, $2, $3, $4, $5 }'
