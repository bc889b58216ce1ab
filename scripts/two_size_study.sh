#!/bin/bash
# A size effect planted in two equal-sphere experiments of different sizes, fitted jointly: on one
# size (or on 5.6-16 mm whose fractures are mostly of the large ones) a size exponent of strength
# (alpha) or of the weakening (beta) reads as a change of sigma_w or cw, which the base fit takes
# (results/diagnosis-power-study.md). Two sizes far enough apart, both in the calibration set, keep
# it apart: `diagnose` then judges it on the held-out experiment (HELD_OUT) or, with none, leaves each
# size out in turn (the base and the extended model refitted on the other). Both are copies of tests/experiments/mini_crush, one with equal spheres of
# LARGE_MM (mini_crush's own 10 mm by default), one with spheres of SMALL_MM, loaded to PMAX_KN; `synth` makes both with the model options given, the base model
# is fitted to both (E and sigma_w, BOBYQA, 12 evaluations), and `diagnose` runs over both.
# Nothing tells `diagnose` what was planted.
#
# usage: scripts/two_size_study.sh OUT_DIR [K] [synth model options of what is planted ...]
#        e.g. scripts/two_size_study.sh OUT 4 --failure size-exponent --alpha 6
#        writes OUT_DIR/{fit.txt,diagnose.txt} and the fit and diagnosis files; prints the verdict.
#        Cost at the defaults (K = 4, 4 repetitions): about 580 runs, 8 minutes on 2 cores (ugmcalib
#        e20f7c8); LARGE_MM=14 LARGE_MASS_G=250 SMALL_MM=8 with a held-out experiment: about 400 runs,
#        1.6 minutes (733a5cb). One size at two heights, for the wall's friction: LARGE_MM=10
#        SMALL_MM=10 LARGE_MASS_G=250 HELD_OUT=large:32 REPETITIONS=8 ... OUT 8 --mu-wall 0.1 (about 630
#        runs by diagnose; 15 minutes beside a test suite, results/diagnosis-power-study.md); judged on a
#        taller specimen instead, as the planted test is: HELD_OUT=tall:400:200 (about 970 runs in all,
#        9 minutes).
# environment: UGMCALIB (default build/apps/ugmcalib); LARGE_MM (10); SMALL_MM (7); LARGE_MASS_G and
#        SMALL_MASS_G (mini_crush's 139); HELD_OUT (empty; 'graded': tests/experiments/mini_graded at
#        PMAX_KN; 'large:KN' or 'small:KN': that size's experiment loaded to KN, id mini_large_held or
#        mini_small_held); 'tall:MASS_G:MOULD_MM': the large spheres' copy of MASS_G in a mould MOULD_MM
#        high, at PMAX_KN, id mini_tall_held),
#        synthesised the same way and held out of the fit, so that it judges the candidates instead
#        of leaving each size out in turn; PMAX_KN (24);
#        TARGET_INERTIAL_NUMBER (2.75e-4); REPETITIONS (4).
set -euo pipefail
cd "$(dirname "$0")/.."
ugm=${UGMCALIB:-build/apps/ugmcalib}
[ $# -ge 1 ] || { echo "usage: $0 OUT_DIR [K] [synth model options ...]" >&2; exit 2; }
out=$1
shift
k=4
if [ $# -ge 1 ] && [[ $1 =~ ^[0-9]+$ ]]; then k=$1; shift; fi
large=${LARGE_MM:-10} small=${SMALL_MM:-7} large_mass=${LARGE_MASS_G:-139} small_mass=${SMALL_MASS_G:-139} pmax=${PMAX_KN:-24} target=${TARGET_INERTIAL_NUMBER:-2.75e-4} repetitions=${REPETITIONS:-4}
number='^[0-9]+(\.[0-9]+)?([eE]-?[0-9]+)?$'
for v in "$large" "$small" "$large_mass" "$small_mass" "$pmax" "$target"; do [[ $v =~ $number ]] || { echo "$0: LARGE_MM, SMALL_MM, LARGE_MASS_G, SMALL_MASS_G, PMAX_KN, TARGET_INERTIAL_NUMBER: numbers, not '$v'" >&2; exit 2; }; done
[[ $k -ge 2 && $repetitions =~ ^[0-9]+$ && $repetitions -ge 2 ]] || { echo "$0: K and REPETITIONS: whole numbers >= 2" >&2; exit 2; }
[ -x "$ugm" ] || { echo "$ugm: not built (cmake --build build)" >&2; exit 2; }
mkdir -p "$out/fixtures/mini_crush" "$out/fixtures/mini_small"
source=tests/experiments/mini_crush/experiment.json
sed -E -e 's/"pmax_kN": *[0-9.eE+-]+/"pmax_kN": '"$pmax"'/' -e 's/"diameter_mm": *[0-9.]+/"diameter_mm": '"$large"'/' \
  -e 's/"mass_g": *[0-9.]+/"mass_g": '"$large_mass"'/' "$source" > "$out/fixtures/mini_crush/experiment.json"
grep -q "\"diameter_mm\": $large" "$out/fixtures/mini_crush/experiment.json" ||
  { echo "$0: could not make the $large mm copy of $source" >&2; exit 2; }
sed -E -e 's/"pmax_kN": *[0-9.eE+-]+/"pmax_kN": '"$pmax"'/' -e 's/"diameter_mm": *[0-9.]+/"diameter_mm": '"$small"'/' \
  -e 's/"mass_g": *[0-9.]+/"mass_g": '"$small_mass"'/' -e 's/"id": *"mini_crush"/"id": "mini_small"/' -e 's/"description": *"[^"]*"/"description": "study fixture: mini_crush with equal spheres of '"$small"' mm"/' \
  "$source" > "$out/fixtures/mini_small/experiment.json"
grep -q "\"diameter_mm\": $small" "$out/fixtures/mini_small/experiment.json" && grep -q '"id": "mini_small"' "$out/fixtures/mini_small/experiment.json" ||
  { echo "$0: could not make the $small mm copy of $source" >&2; exit 2; }
held=
if [ -n "${HELD_OUT:-}" ]; then
  if [ "$HELD_OUT" = graded ]; then
    held=mini_graded
    mkdir -p "$out/fixtures/$held"
    sed -E 's/"pmax_kN": *[0-9.eE+-]+/"pmax_kN": '"$pmax"'/' tests/experiments/mini_graded/experiment.json > "$out/fixtures/$held/experiment.json"
  elif [[ $HELD_OUT =~ ^(large|small):([0-9]+(\.[0-9]+)?)$ ]]; then
    size=${BASH_REMATCH[1]} load=${BASH_REMATCH[2]}
    held=mini_${size}_held
    from=mini_crush
    [ "$size" = small ] && from=mini_small
    mkdir -p "$out/fixtures/$held"
    sed -E -e 's/"pmax_kN": *[0-9.eE+-]+/"pmax_kN": '"$load"'/' -e 's/"id": *"'"$from"'"/"id": "'"$held"'"/' \
      "$out/fixtures/$from/experiment.json" > "$out/fixtures/$held/experiment.json"
    grep -q '"id": "'"$held"'"' "$out/fixtures/$held/experiment.json" || { echo "$0: could not make $held" >&2; exit 2; }
  elif [[ $HELD_OUT =~ ^tall:([0-9]+(\.[0-9]+)?):([0-9]+(\.[0-9]+)?)$ ]]; then
    # The large spheres' copy, taller: MASS_G in a mould MOULD_MM high, loaded to PMAX_KN.
    mass=${BASH_REMATCH[1]} mould=${BASH_REMATCH[3]}
    held=mini_tall_held
    mkdir -p "$out/fixtures/$held"
    sed -E -e 's/"mass_g": *[0-9.]+/"mass_g": '"$mass"'/' -e 's/"height_mm": *[0-9.]+/"height_mm": '"$mould"'/' -e 's/"id": *"mini_crush"/"id": "'"$held"'"/' \
      "$out/fixtures/mini_crush/experiment.json" > "$out/fixtures/$held/experiment.json"
    grep -q '"id": "'"$held"'"' "$out/fixtures/$held/experiment.json" && grep -q "\"height_mm\": $mould" "$out/fixtures/$held/experiment.json" ||
      { echo "$0: could not make $held" >&2; exit 2; }
  else
    echo "$0: HELD_OUT: empty, 'graded', 'large:KN', 'small:KN' or 'tall:MASS_G:MOULD_MM', not '$HELD_OUT'" >&2; exit 2
  fi
fi
cache="$out/cache"
speed=(--target-inertial-number "$target")
start=$SECONDS
for e in mini_crush mini_small $held; do
  # The held-out specimens are other ones (packing seeds 111-, strength seeds 211-): the large
  # spheres' copy loaded further must not be the calibration specimens again.
  first=101
  [ "$e" = "$held" ] && first=111
  "$ugm" synth --experiment "$out/fixtures/$e" --out "$out/$e" --repetitions "$repetitions" \
    --packing-seeds $(seq $first $((first - 1 + repetitions))) --strength-seeds $(seq $((first + 100)) $((first + 99 + repetitions))) \
    --noise-seed $((first - 100)) --sigma-w-MPa 200 --cache "$cache" --quiet "${speed[@]}" "$@" > /dev/null
done
"$ugm" fit --experiment "$out/mini_crush" --experiment "$out/mini_small" --fit E_GPa,sigma_w_MPa --start sigma_w_MPa=200 --algorithm bobyqa \
  --seeds "$k" --max-evals 12 --cache "$cache" --db "$out/runs.sqlite" --out "$out" --quiet "${speed[@]}" > "$out/fit.txt"
"$ugm" diagnose --params "$out/fit_mini_crush_and_mini_small.json" --experiment "$out/mini_crush" --experiment "$out/mini_small" \
  ${held:+--experiment "$out/$held"} --refit-max-evals 10 --cache "$cache" --db "$out/runs.sqlite" --out "$out" --quiet > "$out/diagnose.txt"
echo "planted: ${*:-(base model)}; $((SECONDS - start)) s"
grep "^verdict" "$out/diagnose.txt"
