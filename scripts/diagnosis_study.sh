#!/bin/bash
# The diagnosis's false alarms and power, measured: null datasets made by the base model (different
# packing, strength and noise seeds) and datasets with one candidate planted, each on the two mini
# experiments (tests/experiments/mini_graded, the graded mix, and mini_crush, equal spheres). For
# each: `synth` both, a base fit of E and sigma_w on the graded mix, `diagnose` on both (the equal
# spheres held out), and one table row: what was planted, the verdict, the causes named, the
# runs and the time. Nothing tells `diagnose` what was planted; the table says how often it finds
# it, and how often it finds something in the null data (the design promises at most 5 %).
#
# usage: scripts/diagnosis_study.sh OUT_DIR [NULLS] [K]   (default 5 null datasets, K = 4 seeds)
#        writes OUT_DIR/diagnosis-study.md; each dataset's folder stays under OUT_DIR/work.
#        Cost: about 300-450 mini runs per dataset, 4-8 minutes each on 2 cores.
# environment: UGMCALIB (the binary, default build/apps/ugmcalib); FIT_ON (the calibration experiment,
#        mini_graded by default; mini_crush swaps the roles, as tests/test_diagnosis.cpp); PLANTED (the
#        planted rows to run, by name without "planted_", default all; "none" for the nulls alone);
#        FIXTURES (the folder holding mini_graded and mini_crush, default tests/experiments: another
#        design, a heavier load say, in copies of them); REPETITIONS (the synthetic repetitions, 4);
#        TARGET_INERTIAL_NUMBER (the head speed control's target for every run, synth's and the fit's;
#        diagnose takes the fit's; default the program's); PMAX_KN (both fixtures loaded to this Pmax
#        instead of their own, in copies under OUT_DIR/work/fixtures).
set -euo pipefail
cd "$(dirname "$0")/.."
ugm=${UGMCALIB:-build/apps/ugmcalib}
[ $# -ge 1 ] || { echo "usage: $0 OUT_DIR [NULLS] [K]" >&2; exit 2; }
out=$1 nulls=${2:-5} k=${3:-4}
fit_on=${FIT_ON:-mini_graded} planted=${PLANTED:-all}
fixtures=${FIXTURES:-tests/experiments} repetitions=${REPETITIONS:-4}
speed=()
[ -z "${TARGET_INERTIAL_NUMBER:-}" ] || speed=(--target-inertial-number "$TARGET_INERTIAL_NUMBER")
[[ $repetitions =~ ^[0-9]+$ && $repetitions -ge 2 ]] || { echo "$0: REPETITIONS: a whole number >= 2, not '$repetitions'" >&2; exit 2; }
for e in mini_graded mini_crush; do [ -f "$fixtures/$e/experiment.json" ] || { echo "$0: FIXTURES: no $fixtures/$e/experiment.json" >&2; exit 2; }; done
case $fit_on in mini_graded) held_out=mini_crush ;; mini_crush) held_out=mini_graded ;; *) echo "$0: FIT_ON: mini_graded or mini_crush, not '$fit_on'" >&2; exit 2 ;; esac
[[ $nulls =~ ^[0-9]+$ && $k =~ ^[0-9]+$ && $k -ge 2 ]] || { echo "$0: NULLS and K: whole numbers, K >= 2" >&2; exit 2; }
[ -x "$ugm" ] || { echo "$ugm: not built (cmake --build build)" >&2; exit 2; }
mkdir -p "$out/work"
if [ -n "${PMAX_KN:-}" ]; then
  [[ $PMAX_KN =~ ^[0-9]+(\.[0-9]+)?$ ]] || { echo "$0: PMAX_KN: a load in kN, not '$PMAX_KN'" >&2; exit 2; }
  for e in mini_graded mini_crush; do
    mkdir -p "$out/work/fixtures/$e"
    sed -E 's/"pmax_kN": *[0-9.eE+-]+/"pmax_kN": '"$PMAX_KN"'/' "$fixtures/$e/experiment.json" > "$out/work/fixtures/$e/experiment.json"
    [ "$(grep -c "\"pmax_kN\": $PMAX_KN" "$out/work/fixtures/$e/experiment.json")" = 1 ] || { echo "$0: PMAX_KN: no one pmax_kN in $fixtures/$e/experiment.json" >&2; exit 2; }
  done
  fixtures="$out/work/fixtures"
fi
cache="$out/work/cache"
table="$out/diagnosis-study.md"
rows=()

one() {  # name, seed offset, then the synth model options of what is planted
  local name=$1 offset=$2
  shift 2
  local w="$out/work/$name" start=$SECONDS
  rm -rf "$w"
  mkdir -p "$w"
  local p1=$((100 + offset + 1)) s1=$((200 + offset + 1))
  for e in mini_graded mini_crush; do
    "$ugm" synth --experiment "$fixtures/$e" --out "$w/$e" --repetitions "$repetitions" \
      --packing-seeds $(seq $p1 $((p1 + repetitions - 1))) --strength-seeds $(seq $s1 $((s1 + repetitions - 1))) \
      --noise-seed $((offset + 1)) --sigma-w-MPa 200 --cache "$cache" --quiet "${speed[@]}" "$@" > /dev/null
  done
  "$ugm" fit --experiment "$w/$fit_on" --fit E_GPa,sigma_w_MPa --start sigma_w_MPa=200 --algorithm bobyqa --seeds $k --max-evals 12 \
    --cache "$cache" --db "$w/runs.sqlite" --out "$w" --quiet "${speed[@]}" > "$w/fit.txt"
  "$ugm" diagnose --params "$w/fit_$fit_on.json" --experiment "$w/$fit_on" --experiment "$w/$held_out" --refit-max-evals 10 \
    --cache "$cache" --db "$w/runs.sqlite" --out "$w" --quiet > "$w/diagnose.txt"
  local verdict kind
  verdict=$(sed -n 's/^verdict (\([a-z ]*\)): //p' "$w/diagnose.txt")
  kind=$(sed -n 's/^verdict (\([a-z ]*\)).*/\1/p' "$w/diagnose.txt")
  local runs
  runs=$(sed -n 's/^\([0-9]*\) DEM runs simulated.*/\1/p' "$w/diagnose.txt")
  rows+=("| $name | ${*:-(base model)} | $kind | ${verdict//|//} | $runs | $((SECONDS - start)) s |")
  echo "$name: $kind" >&2
}

for i in $(seq 1 "$nulls"); do one "null_$i" $((10 * i)); done
planted() {  # name, then what one() takes after it: run it when PLANTED names it
  [[ $planted == all || " ${planted//,/ } " == *" $1 "* ]] || return 0
  local name=$1
  shift
  one "planted_$name" "$@"
}
planted seating_offset 0 --instrument miscalibrated --seating-offset-mm 0.3
planted compliance_error 0 --instrument miscalibrated --compliance-error-mm-per-kN 0.03
planted compliance_error_large 0 --instrument miscalibrated --compliance-error-mm-per-kN 0.08
planted max_fractures 0 --weakening repeated --max-fractures 5
planted beta 0 --weakening size-dependent --beta -2
planted beta_positive 0 --weakening size-dependent --beta 2
planted alpha 0 --failure size-exponent --alpha 6
planted next_sieve_share 0 --fragments split --next-sieve-share 0.4
planted mu_wall 0 --mu-wall 0.3

{
  echo "# Diagnosis study: false alarms and power on the mini experiments"
  echo
  echo "Made by \`scripts/diagnosis_study.sh $out $nulls $k\` with $("$ugm" --version) on $(date -u +%Y-%m-%d). Each row: both mini"
  echo "experiments of $fixtures synthesised ($repetitions repetitions, sigma_w 200 MPa, the row's model), a base fit of E and sigma_w on $fit_on (BOBYQA, as the tests)"
  echo "(K = $k, 12 evaluations), \`diagnose\` over $fit_on and the held-out $held_out (K = $k, refits of 10 evaluations)${TARGET_INERTIAL_NUMBER:+, the head speed of every run controlled to I = $TARGET_INERTIAL_NUMBER}."
  echo
  echo "| dataset | planted | verdict | text | runs simulated by diagnose | wall |"
  echo "|---|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
} > "$table"
echo "wrote $table" >&2
