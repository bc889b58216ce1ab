#!/usr/bin/env bash
# The shipped example with a planted cause (issue 16): the four shipped experiments re-made by
# `synth` exactly as they were made (the paper's parameters, 3 repetitions, packing seeds 101-103,
# strength seeds 201-203, noise seed 1) but with the fragment rule `split` planted: 40 % of a
# fractured particle's volume lands one sieve further down than the base model puts it
# (next_sieve_share 0.4; the base model's is 1). Then the base model is fitted to the planted
# single_35kN as the main job fits single_35kN, and `diagnose` runs with K = SEEDS (default 3)
# over the experiments EXPERIMENTS names (default: single_35kN, the calibration set, and
# single_20kN and dense_35kN held out).
# Why not all four at K = 3: dense_50kN's runs are the slowest (about 90 s each) and its held-out
# chi2 the noisiest (at K = 2 its gain's jackknife was [-109, 181], where dense_35kN's was
# [4.9, 36.9]); with it the diagnosis is about 3 hours on the 2-core VM, without it 86 min
# (measured 2026-12-23: 246 runs, results/README).
# EXPERIMENTS="single_35kN single_20kN dense_35kN dense_50kN" runs the whole set.
# Nothing tells diagnose what was planted; each dataset's provenance records it. A run or a
# packing already recorded (the database and cache given) is reused, and a dataset or fit already
# made is kept, so the script may be stopped and started again.
#
# Cost on the 2-core VM: the three dense packings (shared by both dense experiments) and six
# dense runs, about 45 min (dense_50kN may be made beside dense_35kN: 28 min); the fit about 3 min;
# the diagnosis's screening 14 parameter points a seed pair and experiment (a dense_35kN run
# 123-338 s on one thread, two at a time through the run queue; a single-size run about 1 s);
# each extended fit about 76-114 single-size runs (114 at K = 3) and its held-out predictions K
# runs per held-out experiment.
#
# usage: [DB=FILE] [SEEDS=K] [EXPERIMENTS="ID ..."] scripts/planted_example.sh UGMCALIB WORK_DIR [CACHE_DIR]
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
read -r -a ids <<< "${EXPERIMENTS:-single_35kN single_20kN dense_35kN}"
experiment_args=()
for id in "${ids[@]}"; do
  [[ $id =~ ^(single_35kN|single_20kN|dense_35kN|dense_50kN)$ ]] || { echo "planted_example: EXPERIMENTS: '$id' is not one of single_35kN single_20kN dense_35kN dense_50kN" >&2; exit 2; }
  experiment_args+=(--experiment "$data/$id")
done
[ "${ids[0]}" = single_35kN ] || { echo "planted_example: EXPERIMENTS must start with single_35kN, the fit's calibration set" >&2; exit 2; }
say "diagnose over ${ids[*]} (planted), K = $seeds"
"$cli" diagnose --params "$fit" "${experiment_args[@]}" \
  --seeds "$seeds" --db "$db" --cache "$cache" --out "$results" --name planted_fragments
say "done: $results/diagnosis_planted_fragments.md"
