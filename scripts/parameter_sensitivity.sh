#!/bin/bash
# How far one parameter change moves the compression at Pmax, set against what the data can tell
# apart: each change is simulated on the same seed pairs (k, k), k = 1..N, as the parameter set
# it changes (common random numbers), and the mean shift of u(Pmax) is printed beside the seed sd
# and the standard error of the measured repetitions' mean u(Pmax). Issue 14 asks why a fit on one
# load level cannot pin E to 25 % or see Cw at all: this is the measurement.
#
# usage: scripts/parameter_sensitivity.sh EXPERIMENT SEEDS NAME=VALUE [NAME=VALUE ...]
#        e.g. scripts/parameter_sensitivity.sh single_35kN 8 E_GPa=33.75 E_GPa=56.25 cw=0.1 cw=1
#        (the base: the paper's Table 3; single size about 2 s a run on one core once packed)
# environment: UGMCALIB (the binary, default build/apps/ugmcalib), UGMCALIB_DB (run database,
#        default ugmcalib-runs.sqlite; runs already recorded there are reused), UGMCALIB_CACHE
#        (packing cache, default .ugmcalib-cache). EXPERIMENT: an id under experiments/ or a folder.
set -euo pipefail
cd "$(dirname "$0")/.."
ugm=${UGMCALIB:-build/apps/ugmcalib}
db=${UGMCALIB_DB:-ugmcalib-runs.sqlite}
cache=${UGMCALIB_CACHE:-.ugmcalib-cache}
[ $# -ge 3 ] || { echo "usage: $0 EXPERIMENT SEEDS NAME=VALUE [NAME=VALUE ...]" >&2; exit 2; }
experiment=$1 seeds=$2
shift 2
[[ $seeds =~ ^[0-9]+$ && $seeds -ge 2 ]] || { echo "$0: SEEDS '$seeds': expected a whole number >= 2" >&2; exit 2; }
for change in "$@"; do
  [[ $change =~ ^[A-Za-z_]+=[-+0-9.eE]+$ ]] || { echo "$0: '$change': expected NAME=VALUE, e.g. cw=0.1" >&2; exit 2; }
done
[ -x "$ugm" ] || { echo "$ugm: not built (cmake --build build)" >&2; exit 2; }

field() { sed -n "s/.*\"$1\": *\([-0-9.eE+]*\).*/\1/p"; }
run() {  # seed, then simulate options; prints "u_mm bg_percent n_fractured"
  local k=$1
  shift
  local json
  json=$("$ugm" simulate --experiment "$experiment" --packing-seed "$k" --strength-seed "$k" --threads 1 --db "$db" --cache "$cache" --quiet --json "$@")
  echo "$(field max_compression_mm <<<"$json") $(field bg_percent <<<"$json") $(field n_fractured <<<"$json")"
}

declare -a base
for k in $(seq 1 "$seeds"); do base[k]=$(run "$k"); done
measured=$("$ugm" experiments show "$experiment" | awk '$1 ~ /^r[0-9]+$/ && NF >= 6 { print $6 }' | tr '\n' ' ')

echo "$experiment, seeds (k, k) k = 1..$seeds, against the paper's Table 3; u(Pmax): the compression at Pmax"
echo "measured u(Pmax) of the repetitions (mm): $measured"
printf '%-18s %12s %12s %12s %9s %11s\n' change "mean du mm" "sd of du" "se of du" "Bg %" fractures
for change in "" "$@"; do
  rows=""
  for k in $(seq 1 "$seeds"); do
    if [ -z "$change" ]; then now=${base[k]}; else now=$(run "$k" --set "$change"); fi
    rows+="${base[k]} $now"$'\n'
  done
  awk -v name="${change:-Table 3}" -v measured="$measured" '
    NF == 6 { n++; d = $4 - $1; s += d; ss += d * d; bg += $5; fr += $6; u += $4; uu += $4 * $4 }
    END {
      mean = s / n; sd = sqrt((ss - n * mean * mean) / (n - 1));
      printf "%-18s %12.3f %12.3f %12.3f %9.2f %11.1f\n", name, mean, sd, sd / sqrt(n), bg / n, fr / n
      if (name == "Table 3") {
        m = split(measured, v, " "); for (i = 1; i <= m; i++) { a += v[i]; aa += v[i] * v[i] }
        if (m >= 2) { ma = a / m; msd = sqrt((aa - m * ma * ma) / (m - 1)) }
        usd = sqrt((uu - u * u / n) / (n - 1))
        printf "  (seed sd of u(Pmax) %.3f mm; measured mean %.3f mm, sd %.3f, standard error of the mean %.3f over %d repetitions)\n", usd, ma, msd, msd / sqrt(m), m
      }
    }' <<<"$rows"
done
