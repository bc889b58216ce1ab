#!/usr/bin/env bash
# The shipped example with a planted cause (issue 16): the four shipped experiments re-made by
# `synth` exactly as they were made (the paper's parameters, 3 repetitions, packing seeds 101-103,
# strength seeds 201-203, noise seed 1) but with the fragment rule `split` planted: 40 % of a
# fractured particle's volume lands one sieve further down than the base model puts it
# (next_sieve_share 0.4; the base model's is 1). Then the base model is fitted to the planted
# single_35kN as the main job fits single_35kN, and `diagnose` runs over the four with K = SEEDS
# (default 3: at K = 2 the held-out gain's jackknife, t 12.7 on one degree of freedom, could not
# confirm the fragment rule, results/README).
# Nothing tells diagnose what was planted; each dataset's provenance records it. A run or a
# packing already recorded (the database and cache given) is reused, and a dataset or fit already
# made is kept, so the script may be stopped and started again.
#
# Cost on the 2-core VM: the three dense packings (shared by both dense experiments) and six
# dense runs, about 45 min (dense_50kN may be made beside dense_35kN: 28 min); the fit about 3 min;
# the diagnosis's screening at K = 2, 112 runs (56 dense), about 2 hours through its run queue on
# a quiet machine, and 56 runs (28 dense) more for each seed beyond; each extended fit and its
# held-out predictions 15-30 min more (a refit of beta at K = 2 simulated 82 runs).
#
# usage: [DB=FILE] [SEEDS=K] scripts/planted_example.sh UGMCALIB WORK_DIR [CACHE_DIR]
#   writes WORK_DIR/experiments/planted_fragments/<id>/, WORK_DIR/results/ (the fit and the
#   diagnosis report) and the database DB (default WORK_DIR/runs.sqlite). WORK_DIR "." (the
#   repository) makes the shipped files in place, their paths relative.
set -euo pipefail
cli=$1
work=${2%/}
cache=${3:-$work/cache}
prefix=$work/
[ "$work" = "." ] && prefix=
data=${prefix}experiments/planted_fragments
results=${prefix}results
db=${DB:-${prefix}runs.sqlite}
mkdir -p "$data" "$results" "$cache"
planted=(--fragments split --next-sieve-share 0.4)
say() { echo "[$(date -u +%H:%M:%S)] $*"; }

for id in single_35kN single_20kN dense_35kN dense_50kN; do
  out=$data/$id
  if [ -f "$out/experiment.json" ]; then say "$out exists: kept"; continue; fi
  say "synth $id with ${planted[*]}"
  "$cli" synth --experiment "$id" "${planted[@]}" --cache "$cache" --out "$out"
done

fit=$results/fit_planted_fragments_single_35kN.json
if [ ! -f "$fit" ]; then
  say "fit of the base model on the planted single_35kN"
  # BOBYQA, the default when the shipped fit was made (its runs, and the diagnosis's reuse of them)
  "$cli" fit --experiment "$data/single_35kN" --name planted_fragments_single_35kN --algorithm bobyqa --db "$db" --cache "$cache" --out "$results"
fi

seeds=${SEEDS:-3}
[[ $seeds =~ ^[0-9]+$ ]] && ((seeds >= 2)) || { echo "planted_example: SEEDS=$seeds: a whole number >= 2 expected" >&2; exit 2; }
say "diagnose over the four planted experiments, K = $seeds"
"$cli" diagnose --params "$fit" \
  --experiment "$data/single_35kN" --experiment "$data/single_20kN" --experiment "$data/dense_35kN" --experiment "$data/dense_50kN" \
  --seeds "$seeds" --db "$db" --cache "$cache" --out "$results" --name planted_fragments
say "done: $results/diagnosis_planted_fragments.md"
