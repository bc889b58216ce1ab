#!/bin/bash
# A size effect planted in two equal-sphere experiments of different sizes, fitted jointly: on one
# size (or on 5.6-16 mm whose fractures are mostly of the large ones) a size exponent of strength
# (alpha) or of the weakening (beta) reads as a change of sigma_w or cw, which the base fit takes
# (results/diagnosis-power-study.md). Two sizes far enough apart, both in the calibration set, keep
# it apart: `diagnose` then leaves each out in turn (the base and the extended model refitted on the
# other) to judge it. Both are tests/experiments/mini_crush (10 mm spheres) and a copy with spheres
# of SMALL_MM, loaded to PMAX_KN; `synth` makes both with the model options given, the base model
# is fitted to both (E and sigma_w, BOBYQA, 12 evaluations), and `diagnose` runs over both.
# Nothing tells `diagnose` what was planted.
#
# usage: scripts/two_size_study.sh OUT_DIR [K] [synth model options of what is planted ...]
#        e.g. scripts/two_size_study.sh OUT 4 --failure size-exponent --alpha 6
#        writes OUT_DIR/{fit.txt,diagnose.txt} and the fit and diagnosis files; prints the verdict.
#        Cost at the defaults (K = 4, 4 repetitions): about 580 runs, 8 minutes on 2 cores.
# environment: UGMCALIB (default build/apps/ugmcalib); SMALL_MM (7); PMAX_KN (24);
#        TARGET_INERTIAL_NUMBER (2.75e-4); REPETITIONS (4).
set -euo pipefail
cd "$(dirname "$0")/.."
ugm=${UGMCALIB:-build/apps/ugmcalib}
[ $# -ge 1 ] || { echo "usage: $0 OUT_DIR [K] [synth model options ...]" >&2; exit 2; }
out=$1
shift
k=4
if [ $# -ge 1 ] && [[ $1 =~ ^[0-9]+$ ]]; then k=$1; shift; fi
small=${SMALL_MM:-7} pmax=${PMAX_KN:-24} target=${TARGET_INERTIAL_NUMBER:-2.75e-4} repetitions=${REPETITIONS:-4}
number='^[0-9]+(\.[0-9]+)?([eE]-?[0-9]+)?$'
for v in "$small" "$pmax" "$target"; do [[ $v =~ $number ]] || { echo "$0: SMALL_MM, PMAX_KN, TARGET_INERTIAL_NUMBER: numbers, not '$v'" >&2; exit 2; }; done
[[ $k -ge 2 && $repetitions =~ ^[0-9]+$ && $repetitions -ge 2 ]] || { echo "$0: K and REPETITIONS: whole numbers >= 2" >&2; exit 2; }
[ -x "$ugm" ] || { echo "$ugm: not built (cmake --build build)" >&2; exit 2; }
mkdir -p "$out/fixtures/mini_crush" "$out/fixtures/mini_small"
source=tests/experiments/mini_crush/experiment.json
sed -E 's/"pmax_kN": *[0-9.eE+-]+/"pmax_kN": '"$pmax"'/' "$source" > "$out/fixtures/mini_crush/experiment.json"
sed -E -e 's/"pmax_kN": *[0-9.eE+-]+/"pmax_kN": '"$pmax"'/' -e 's/"diameter_mm": *[0-9.]+/"diameter_mm": '"$small"'/' \
  -e 's/"id": *"mini_crush"/"id": "mini_small"/' -e 's/"description": *"[^"]*"/"description": "study fixture: mini_crush with equal spheres of '"$small"' mm"/' \
  "$source" > "$out/fixtures/mini_small/experiment.json"
grep -q "\"diameter_mm\": $small" "$out/fixtures/mini_small/experiment.json" && grep -q '"id": "mini_small"' "$out/fixtures/mini_small/experiment.json" ||
  { echo "$0: could not make the $small mm copy of $source" >&2; exit 2; }
cache="$out/cache"
speed=(--target-inertial-number "$target")
start=$SECONDS
for e in mini_crush mini_small; do
  "$ugm" synth --experiment "$out/fixtures/$e" --out "$out/$e" --repetitions "$repetitions" \
    --packing-seeds $(seq 101 $((100 + repetitions))) --strength-seeds $(seq 201 $((200 + repetitions))) \
    --noise-seed 1 --sigma-w-MPa 200 --cache "$cache" --quiet "${speed[@]}" "$@" > /dev/null
done
"$ugm" fit --experiment "$out/mini_crush" --experiment "$out/mini_small" --fit E_GPa,sigma_w_MPa --start sigma_w_MPa=200 --algorithm bobyqa \
  --seeds "$k" --max-evals 12 --cache "$cache" --db "$out/runs.sqlite" --out "$out" --quiet "${speed[@]}" > "$out/fit.txt"
"$ugm" diagnose --params "$out/fit_mini_crush_and_mini_small.json" --experiment "$out/mini_crush" --experiment "$out/mini_small" \
  --refit-max-evals 10 --cache "$cache" --db "$out/runs.sqlite" --out "$out" --quiet > "$out/diagnose.txt"
echo "planted: ${*:-(base model)}; $((SECONDS - start)) s"
grep "^verdict" "$out/diagnose.txt"
