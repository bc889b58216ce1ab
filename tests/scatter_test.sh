#!/usr/bin/env bash
# `ugmcalib scatter` on a small experiment: one row per m with the Bg spread of N seeds, the
# measured spread beside it, a plot; asked again it simulates nothing.
# usage: scatter_test.sh UGMCALIB MINI_CRUSH_EXPERIMENT WORK_DIR
set -u
cli=$1; mini=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
"$cli" synth --experiment "$mini" --out data --repetitions 2 --cache cache --quiet >/dev/null || fail "synth"
args=(scatter --experiment data --seeds 3 --m 2,6 --vary strength --cache cache --db runs.sqlite --out out --quiet)
"$cli" "${args[@]}" > first.txt || fail "scatter"
[ -s out/scatter_mini_crush.json ] && [ -s out/scatter_mini_crush.png ] || fail "no result file or plot"
grep -q "6 DEM runs simulated, 0 reused" first.txt || fail "expected 6 runs (2 m x 3 seeds): $(tail -1 first.txt)"
n=$(grep -c '"bg_sd_ratio_first_to_this"' out/scatter_mini_crush.json)
[ "$n" -eq 2 ] || fail "expected one row per m, found $n"
# --vary strength keeps packing seed 1: every pair starts with 1.
grep -A14 '"seed_pairs"' out/scatter_mini_crush.json | tr -d ' \n' | grep -q '\[\[1,1\],\[1,2\],\[1,3\]\]' || fail "seed pairs are not (1, k)"
# The anatomy: the paper's measure over the 3 choose 3 = 1 triple, a row of descriptors per seed,
# and the figure of every seed's curve.
grep -q "curves deviate from their mean by [0-9.]* % (median over 1 triples" first.txt || fail "no deviation from the mean curve"
[ "$(grep -cE '^1/[123] ' first.txt)" -eq 3 ] || fail "expected a descriptor row per seed"
[ -s out/scatter_mini_crush_anatomy.png ] && [ -s out/scatter_mini_crush_anatomy.gp ] || fail "no anatomy figure"
grep -q '"top_protrusion_mm"' out/scatter_mini_crush.json || fail "no descriptors in the JSON"
"$cli" "${args[@]}" > second.txt || fail "second scatter"
grep -q "0 DEM runs simulated, 6 reused" second.txt || fail "a repeated scatter simulated again: $(tail -1 second.txt)"
# --first-seed moves the seed range (a dataset's repetitions use 101, 102, ...); 0 is refused.
"$cli" scatter --experiment data --seeds 2 --m 2 --vary strength --first-seed 2 --cache cache --db runs.sqlite --out moved --quiet > moved.txt ||
  fail "scatter --first-seed 2"
grep -A10 '"seed_pairs"' moved/scatter_mini_crush.json | tr -d ' \n' | grep -q '\[\[2,2\],\[2,3\]\]' || fail "--first-seed 2: seed pairs are not (2, 2..3)"
"$cli" scatter --experiment data --seeds 2 --first-seed 0 --cache cache --db runs.sqlite --out zero --quiet > zero.txt 2>&1 && fail "--first-seed 0 was accepted"
grep -q "first-seed 0" zero.txt || fail "--first-seed 0: no message naming it: $(cat zero.txt)"
echo "scatter: $(sed -n 3,4p first.txt | tr -s ' ')"
