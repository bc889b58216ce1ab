#!/bin/bash
# Do a fit's 95 % intervals hold the truth 95 % of the time? (issue 17: fewer runs must not make
# them dishonest.) Ten synthetic mini datasets (tests/experiments/mini_crush, equal spheres, and
# mini_graded, the graded mix, in turn), each made by the base model at its own known E and sigma_w
# (spread over the search range that mini data can see) with its own packing, strength and noise
# seeds; each fitted as the command line fits by default (--algorithm gauss-newton, its default
# points) or by the search named; one row per dataset and the count of intervals that hold the truth.
#
# usage: scripts/coverage_study.sh OUT_DIR [ALGORITHM] [K] [MAX_EVALS]
#        (default gauss-newton, K = 8 seeds as the main job, the algorithm's default points); writes
#        OUT_DIR/coverage-<algorithm>.md. Cost on the 2-core VM: Gauss-Newton at K = 8, 64-136 mini
#        runs a dataset, 7 minutes in all; BOBYQA at K = 8, 176-256 runs a dataset, about 20 minutes.
# environment: UGMCALIB (the binary, default build/apps/ugmcalib).
set -euo pipefail
cd "$(dirname "$0")/.."
ugm=${UGMCALIB:-build/apps/ugmcalib}
[ $# -ge 1 ] || { echo "usage: $0 OUT_DIR [ALGORITHM] [K] [MAX_EVALS]" >&2; exit 2; }
out=$1 algorithm=${2:-gauss-newton} k=${3:-8} max_evals=${4:-}
[[ $k =~ ^[0-9]+$ && $k -ge 2 ]] || { echo "$0: K: a whole number >= 2, not '$k'" >&2; exit 2; }
[[ -z $max_evals || $max_evals =~ ^[0-9]+$ ]] || { echo "$0: MAX_EVALS: a whole number, not '$max_evals'" >&2; exit 2; }
[[ $algorithm =~ ^[a-z-]+$ ]] || { echo "$0: ALGORITHM: e.g. gauss-newton or bobyqa, not '$algorithm'" >&2; exit 2; }
[ -x "$ugm" ] || { echo "$ugm: not built (cmake --build build)" >&2; exit 2; }
mkdir -p "$out/work"
cache="$out/work/cache"
table="$out/coverage-$algorithm.md"
budget=()
[ -n "$max_evals" ] && budget=(--max-evals "$max_evals")

# dataset | experiment | E_GPa | sigma_w_MPa (a spread of both, not a grid: each pair once)
truths=(
  "1|mini_crush|30|160" "2|mini_graded|40|260" "3|mini_crush|55|220" "4|mini_graded|70|180" "5|mini_crush|85|300"
  "6|mini_graded|35|320" "7|mini_crush|45|200" "8|mini_graded|60|240" "9|mini_crush|75|280" "10|mini_graded|50|150"
)
rows=() held_e=0 held_s=0 runs_total=0 start_all=$SECONDS

holds() {  # low high truth: 1 when low <= truth <= high
  awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { print (a != "" && b != "" && a <= t && t <= b) ? 1 : 0 }'
}
interval_of() {  # fit text, parameter: "low high" from its "95 % [low, high]" line, or nothing
  sed -n "s/^  $2 .*95 % \[\([-0-9.e+]*\), \([-0-9.e+]*\)\].*/\1 \2/p" "$1"
}

for row in "${truths[@]}"; do
  IFS='|' read -r i experiment e_true s_true <<< "$row"
  w="$out/work/dataset_$i"
  rm -rf "$w"
  mkdir -p "$w"
  p=$((700 + 10 * i)) s=$((800 + 10 * i))
  "$ugm" synth --experiment "tests/experiments/$experiment" --out "$w/data" --repetitions 4 \
    --packing-seeds $((p + 1)) $((p + 2)) $((p + 3)) $((p + 4)) --strength-seeds $((s + 1)) $((s + 2)) $((s + 3)) $((s + 4)) \
    --noise-seed $((900 + i)) --E-GPa "$e_true" --sigma-w-MPa "$s_true" --cache "$cache" --quiet > /dev/null
  begin=$SECONDS
  "$ugm" fit --experiment "$w/data" --fit E_GPa,sigma_w_MPa --algorithm "$algorithm" --seeds "$k" "${budget[@]}" \
    --cache "$cache" --db "$w/runs.sqlite" --out "$w" --quiet > "$w/fit.txt"
  read -r e_lo e_hi <<< "$(interval_of "$w/fit.txt" E_GPa)"
  read -r s_lo s_hi <<< "$(interval_of "$w/fit.txt" sigma_w_MPa)"
  he=$(holds "${e_lo:-}" "${e_hi:-}" "$e_true") hs=$(holds "${s_lo:-}" "${s_hi:-}" "$s_true")
  held_e=$((held_e + he)) held_s=$((held_s + hs))
  runs=$(sed -n 's/.*evaluations, \([0-9]*\) DEM runs simulated.*/\1/p' "$w/fit.txt")
  runs_total=$((runs_total + ${runs:-0}))
  mark() { [ "$1" = 1 ] && echo yes || echo "**no**"; }
  rows+=("| $i | $experiment | $e_true | [${e_lo:-?}, ${e_hi:-?}] | $(mark "$he") | $s_true | [${s_lo:-?}, ${s_hi:-?}] | $(mark "$hs") | ${runs:-?} | $((SECONDS - begin)) s |")
  echo "dataset $i: E $(mark "$he"), sigma_w $(mark "$hs")" >&2
done

{
  echo "# Coverage of the fit's 95 % intervals: $algorithm"
  echo
  echo "Made by \`scripts/coverage_study.sh $out $algorithm $k${max_evals:+ $max_evals}\` with $("$ugm" --version) on $(date -u +%Y-%m-%d), $((SECONDS - start_all)) s in all."
  echo "Each dataset: the experiment synthesised by the base model at the true E and sigma_w (4 repetitions, packing seeds"
  echo "700 + 10 i + 1..4, strength seeds 800 + 10 i + 1..4, noise seed 900 + i), then \`fit --fit E_GPa,sigma_w_MPa"
  echo "--algorithm $algorithm --seeds $k${max_evals:+ --max-evals $max_evals}\` from the default start (45 GPa, 300 MPa)."
  echo
  echo "| dataset | experiment | E true (GPa) | E 95 % | holds | sigma_w true (MPa) | sigma_w 95 % | holds | DEM runs | fit wall |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
  echo
  echo "Intervals that hold the truth: E $held_e of ${#truths[@]}, sigma_w $held_s of ${#truths[@]} (95 % intervals: 9.5 expected,"
  echo "8 or more in 10 with probability 0.99 when they are honest). DEM runs of the fits: $runs_total."
} > "$table"
echo "wrote $table" >&2
