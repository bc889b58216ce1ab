#!/usr/bin/env bash
# `ugmcalib validate` on a small synthetic experiment: it writes the validation file and plot, its
# numbers are the runs it recorded, and asked again it simulates nothing.
# usage: validate_test.sh UGMCALIB MINI_CRUSH_EXPERIMENT WORK_DIR
set -u
cli=$1; mini=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
"$cli" synth --experiment "$mini" --out held_out --repetitions 2 --cache cache --quiet >/dev/null || fail "synth"
# A parameter file: the uncertainty at the paper's values, without a search. K seeds: with 2, the
# 100-sphere specimens can fracture the same particles at sigma_w +- 10 % and leave no interval.
k=4
"$cli" fit --experiment held_out --fit E,sigma_w --seeds $k --max-evals 0 --cache cache --db runs.sqlite --out fit --quiet >/dev/null ||
  fail "fit --max-evals 0"
args=(validate --params fit/fit_mini_crush.json --experiment held_out --seeds $k --cache cache --db runs.sqlite --out out --quiet)
"$cli" "${args[@]}" > first.txt || fail "validate"
[ -s out/validation.json ] || fail "no validation file"
[ -s out/validation_mini_crush.png ] && [ -s out/validation_mini_crush.csv ] && [ -s out/validation_mini_crush.gp ] || fail "no plot"
field() { grep -o "\"$1\": [^,]*" "$2" | head -1 | sed 's/.*: //'; }
first=$(field runs_simulated out/validation.json)
# K seeds at the fitted point (recorded by the fit already) plus K for each parameter with an
# interval, which is propagated at +1 se (sigma_w at least; E too when K seeds see it).
propagated=$(tr -d '\n ' < out/validation.json | grep -o '"propagated":\[[^]]*\]' | head -1 | grep -o '"[A-Za-z_]*"' | grep -vc propagated)
[ "$propagated" -ge 1 ] || fail "nothing propagated: $(grep -A3 '"propagated"' out/validation.json)"
[ "$first" -eq $((k * propagated)) ] ||
  fail "first validate simulated $first runs, expected $((k * propagated)) for $propagated propagated (the fit had recorded the other $k)"
for key in curve_error_max_percent curve_error_rms_percent inside_band_percent bg_sim_mean_percent bg_sim_min_percent bg_sim_max_percent bg_meas_mean_percent; do
  grep -q "\"$key\": [-0-9]" out/validation.json || fail "validation file lacks $key"
done
# The sieves, class by class: the class the 10 mm spheres lose and the one they reach are compared.
grep -q '"class": "sieve 8 mm"' out/validation.json && grep -q '"class": "sieve 4 mm"' out/validation.json ||
  fail "validation file lacks the per-sieve misfits: $(grep -c '"class"' out/validation.json) classes"
cp out/validation.json first.json
"$cli" "${args[@]}" > second.txt || fail "second validate"
second=$(field runs_simulated out/validation.json)
[ "$second" -eq 0 ] || fail "a repeated validate simulated $second runs"
grep -q "0 DEM runs simulated, $((k + k * propagated)) reused" second.txt || fail "the second call did not say it reused every run: $(tail -1 second.txt)"
for key in curve_error_max_percent bg_sim_mean_percent inside_band_percent; do
  [ "$(field $key first.json)" = "$(field $key out/validation.json)" ] || fail "$key changed on the second call"
done
echo "validate: $first runs simulated, then 0 on the second call; $(sed -n 2p first.txt)"
