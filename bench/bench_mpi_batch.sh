#!/usr/bin/env bash
# A validation batch of single-size seeds (`validate --no-propagate` of the shipped single_35kN fit
# on EXPERIMENT, SEEDS seed pairs) spread over 1 and 2 MPI worker ranks of one thread each, beside the same batch without MPI, in interleaved
# rounds; prints each round, the best of each, the speed-up from 1 to 2 ranks, what rank 0 spends
# per run handing out and recording, and the number of ranks that cost lets it keep busy. Not a test.
#
# usage: bench/bench_mpi_batch.sh [BUILD_DIR] [SEEDS] [ROUNDS] [EXPERIMENT]   (defaults: build 8 2 single_20kN)
# needs: a build with MPI (libopenmpi-dev) and mpirun (openmpi-bin).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
seeds=${2:-8}
rounds=${3:-2}
experiment=${4:-single_20kN}
cli=$build/apps/ugmcalib
[[ -x $cli ]] || { echo "bench_mpi_batch: $cli not built" >&2; exit 2; }
[[ $seeds =~ ^[0-9]+$ && $rounds =~ ^[0-9]+$ ]] || { echo "bench_mpi_batch: SEEDS and ROUNDS: whole numbers expected" >&2; exit 2; }
command -v mpirun > /dev/null || { echo "bench_mpi_batch: mpirun not installed (apt-get install openmpi-bin)" >&2; exit 2; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
study=(validate --params "$root/results/fit_single_35kN.json" --experiment "$experiment" --experiments-root "$root/experiments"
       --no-propagate --cache cache --quiet)
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores; $(git -C "$root" rev-parse --short HEAD)"
echo "validate $experiment, $seeds seed pairs, $rounds rounds; one thread per worker rank; packings cached first"
"$cli" "${study[@]}" --seeds "$seeds" --db warm.sqlite --out warm >/dev/null  # the packings, cached for all
seconds() { local t0 t1; t0=$(date +%s.%N); "$@" >/dev/null 2>>"$work/err"; t1=$(date +%s.%N); awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }'; }
declare -A best=()
keep_best() { awk -v a="${best[$1]:-1e99}" -v b="$2" 'BEGIN { exit !(b < a) }' && best[$1]=$2 || true; }
for ((r = 1; r <= rounds; ++r)); do
  rm -f ./*.sqlite*
  t0=$(seconds "$cli" "${study[@]}" --seeds "$seeds" --db plain.sqlite --out plain)
  t1=$(OMP_NUM_THREADS=1 seconds mpirun --oversubscribe -np 2 "$cli" "${study[@]}" --seeds "$seeds" --db one.sqlite --out one)
  t2=$(OMP_NUM_THREADS=1 seconds mpirun --oversubscribe -np 3 "$cli" "${study[@]}" --seeds "$seeds" --db two.sqlite --out two)
  echo "round $r: without MPI (2 seeds at once) ${t0} s; 1 worker rank ${t1} s; 2 worker ranks ${t2} s"
  keep_best plain "$t0"; keep_best one "$t1"; keep_best two "$t2"
done
echo "best: without MPI ${best[plain]} s, 1 rank ${best[one]} s, 2 ranks ${best[two]} s"
awk -v a="${best[one]}" -v b="${best[two]}" -v c="${best[plain]}" \
  'BEGIN { printf "speed-up 1 -> 2 worker ranks: x%.2f (ideal x2); 2 ranks against 2 threads without MPI: x%.2f\n", a / b, c / b }'
grep "^MPI: .* on 2 worker ranks" "$work/err" | tail -1
launch=$(seconds mpirun --oversubscribe -np 3 "$cli" --version)
echo "launching mpirun -np 3 and announcing the workers (ugmcalib --version): ${launch} s, part of each MPI figure above"
echo "expected scaling: N worker ranks run N seeds at once while rank 0's time per run (above) times N stays below a run's time;"
echo "beyond the rank count printed above, rank 0 is the bottleneck (its share is the SQLite record of each run)"
