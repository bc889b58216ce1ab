#!/usr/bin/env bash
# The shipped example with a planted cause (issue 16): the four shipped experiments re-made by
# `synth` exactly as they were made (the paper's parameters, 3 repetitions, packing seeds 101-103,
# strength seeds 201-203, noise seed 1) but with the fragment rule `split` planted: 40 % of a
# fractured particle's volume lands one sieve further down than the base model puts it
# (next_sieve_share 0.4; the base model's is 1). Then the base model is fitted to the planted
# single_35kN as the main job fits single_35kN, and `diagnose` runs over the four with K = 2.
# Nothing tells diagnose what was planted; each dataset's provenance records it. A run or a
# packing already recorded (the database and cache given) is reused, so the script may be
# stopped and started again.
#
# Cost on the 2-core VM: the three dense packings (shared by both dense experiments) and six
# dense runs, about 35-60 min; the fit about 2 min; the diagnosis's 112 runs (56 dense) about
# 90-100 min through its run queue; the extended fit and its held-out predictions about 10 min.
#
# usage: scripts/planted_example.sh UGMCALIB WORK_DIR [CACHE_DIR]
#   writes WORK_DIR/experiments/planted_fragments_<id>/, WORK_DIR/results/ (the fit and the
#   diagnosis report) and WORK_DIR/runs.sqlite; copy the first two into experiments/ and
#   results/ once it is done.
set -euo pipefail
cli=$1
work=$2
cache=${3:-$work/cache}
mkdir -p "$work/experiments" "$work/results" "$cache"
db=$work/runs.sqlite
planted=(--fragments split --next-sieve-share 0.4)
say() { echo "[$(date -u +%H:%M:%S)] $*"; }

for id in single_35kN single_20kN dense_35kN dense_50kN; do
  out=$work/experiments/planted_fragments_$id
  if [ -f "$out/experiment.json" ]; then say "$out exists: kept"; continue; fi
  say "synth $id with ${planted[*]}"
  "$cli" synth --experiment "$id" "${planted[@]}" --cache "$cache" --out "$out"
done

fit=$work/results/fit_planted_fragments_single_35kN.json
if [ ! -f "$fit" ]; then
  say "fit of the base model on the planted single_35kN"
  "$cli" fit --experiment "$work/experiments/planted_fragments_single_35kN" --name planted_fragments_single_35kN \
    --db "$db" --cache "$cache" --out "$work/results"
fi

say "diagnose over the four planted experiments, K = 2"
"$cli" diagnose --params "$fit" \
  --experiment "$work/experiments/planted_fragments_single_35kN" --experiment "$work/experiments/planted_fragments_single_20kN" \
  --experiment "$work/experiments/planted_fragments_dense_35kN" --experiment "$work/experiments/planted_fragments_dense_50kN" \
  --seeds 2 --db "$db" --cache "$cache" --out "$work/results" --name planted_fragments
say "done: $work/results/diagnosis_planted_fragments.md"
