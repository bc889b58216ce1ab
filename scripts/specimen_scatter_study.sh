#!/bin/bash
# The specimen-scatter study of issue 14: how far simulated specimens scatter by the paper's own
# measure (the softest and stiffest curves' largest deviation from their mean curve, median over
# every triple of seeds), for packing-v2's preparation, the laboratory-like one, and each factor of
# it changed alone; on single_35kN at Table 3 with the seed pairs (k, k), k = 1..N, of the fit.
# Each row is one `ugmcalib scatter` study (runs are reused from the run database when recorded);
# results/specimen-scatter/<row>/ keeps its JSON, table and figures, and results/specimen-scatter.md
# gathers the rows. Then the head speed (1 mm/s, the paper's, against the controlled speed) on two
# seeds, and the deposition time of both preparations.
#
# usage: scripts/specimen_scatter_study.sh [SEEDS]        (default 8; 16 single-size runs a minute
#        on 2 cores, the 1 mm/s runs about 3 minutes each; about 30 minutes in all from scratch)
# environment: UGMCALIB (the binary, default build/apps/ugmcalib), UGMCALIB_DB (run database,
#        default ugmcalib-runs.sqlite), OUT (default results)
set -euo pipefail
cd "$(dirname "$0")/.."
ugm=${UGMCALIB:-build/apps/ugmcalib}
db=${UGMCALIB_DB:-ugmcalib-runs.sqlite}
out=${OUT:-results}
seeds=${1:-8}
experiment=single_35kN
[[ $seeds =~ ^[0-9]+$ && $seeds -ge 3 ]] || { echo "usage: $0 [SEEDS >= 3]" >&2; exit 2; }
[ -x "$ugm" ] || { echo "$ugm: not built (cmake --build build)" >&2; exit 2; }

# The laboratory-like preparation is the default since issue 14 (packing-v4: stiffened in
# sub-stages). The factors were measured one at a time on packing-v3 (the same, stiffened in
# decades), so every ablation row spells packing-v3 out and keeps the runs it was recorded with;
# packing-v2 is spelled out as well.
v3="--stiffening-substages 1 --stiffening-steps 2500"
legacy="--layers 1 --strike-off 0 --levelling-plate-kPa 0 --handover-rms-speed-mm-per-s 0 --porosity-tolerance 0.0075 $v3"
# name | what changes | scatter options
rows=(
  "packing-v2|packing-v2 (the default before issue 14): one pour, porosity to the highest sphere top, within 0.0075|$legacy"
  "laboratory|laboratory-like (packing-v4, the default): 4 layers, top struck off at 0.25 d_max, 2.5 kPa levelling plate (19.6 N), stiffened in 10 steps per decade of at most 500, settled towards 0.1 mm/s (rattlers: 1-10 mm/s), porosity within 0.002|"
  "packing-v3|packing-v3 (the default from issue 14 to its sub-stages): laboratory, but stiffened in decades of at most 2500 steps; the rows below change one factor of it|$v3"
  "tolerance-0.0075|packing-v3, but the porosity tuned to within 0.0075 only (as packing-v2)|--porosity-tolerance 0.0075 $v3"
  "no-strike-off|packing-v3, but the top not struck off|--strike-off 0 $v3"
  "strike-off-0.2|packing-v3, but struck off at 0.2 d_max|--strike-off 0.2 $v3"
  "one-pour|packing-v3, but filled in one pour|--layers 1 $v3"
  "eight-layers|packing-v3, but 8 layers|--layers 8 $v3"
  "no-plate|packing-v3, but no levelling plate (porosity to the highest top)|--levelling-plate-kPa 0 $v3"
  "plate-6.4kPa|packing-v3, but a 6.4 kPa levelling plate (50 N)|--levelling-plate-kPa 6.4 $v3"
  "not-settled|packing-v3, but handed over unsettled (the stiffening leaves 1-2 cm/s)|--handover-rms-speed-mm-per-s 0 $v3"
  "bedded-5kN|packing-v3, plus bedding in under 5 kN on the plate|--bedding-load-kN 5 $v3"
  "fixed-mu-dep|packing-v3, but mu_dep fixed at 0.505 for every seed (not tuned to the porosity)|--fixed-deposition-friction 0.505 $v3"
  "head-10mm-s|packing-v3, but the head at a fixed 10 mm/s (controlled: 30-160 mm/s)|--speed-mm-per-s 10 $v3"
)

report=$out/specimen-scatter.md
mkdir -p "$out/specimen-scatter"
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT

# One row of the table from a scatter study's printed table.
summarise() {
  local table=$1
  local measure
  measure=$(sed -n 's/^m [0-9.]*: curves deviate from their mean by \([0-9.]*\) % (median over \([0-9]*\) triples; \([0-9.]*-[0-9.]*\) %).*/\1 % (\3 %, \2 triples)/p' "$table")
  awk -v measure="$measure" '
    $1 ~ /^[0-9]+\/[0-9]+$/ {
      n++; u = $8; bg = $9; top += $4; early += $11
      # runs recorded before issue 14 hold neither the head contacts nor the porosity at the preload
      if ($10 == "n/a") headless = 1; else head += $10
      if ($3 == "n/a") philess = 1; else phi += $3
      if (n == 1 || u < umin) umin = u; if (n == 1 || u > umax) umax = u
      sbg += bg; sbg2 += bg * bg; su += u; su2 += u * u
    }
    END {
      mbg = sbg / n; sdbg = sqrt((sbg2 - n * mbg * mbg) / (n - 1)); mu = su / n; sdu = sqrt((su2 - n * mu * mu) / (n - 1))
      printf "| %s | %.2f-%.2f (sd %.2f) | %.2f (sd %.2f) | %.1f | %s | %.1f | %s |", measure, umin, umax, sdu, mbg, sdbg, top / n,
             headless ? "n/a" : sprintf("%.1f", head / n), early / n, philess ? "n/a" : sprintf("%.4f", phi / n)
    }' "$table"
}

{
  echo "# Specimen-to-specimen scatter: where it comes from, and a preparation like the laboratory's"
  echo
  echo "Made by \`scripts/specimen_scatter_study.sh $seeds\` with $("$ugm" --version) on $(date -u +%Y-%m-%d);"
  echo "$experiment at the paper's Table 3 (E 45 GPa, sigma_w 300 MPa, Cw 0.3, m 3.87), $seeds seed pairs (k, k),"
  echo "k = 1..$seeds: each its own packing and its own strengths."
  echo
  echo "**The measure** is the paper's: the softest and stiffest of three force-displacement curves"
  echo "deviate from their mean curve by up to 25 % in its laboratory (single size; about 12 % for the"
  echo "dense material). Here: the largest |F_i(u) - mean F(u)| / mean F(u) over the three curves and over"
  echo "u where the mean force is at least 20 % of Pmax, up to the smallest compression at which one of"
  echo "them reaches Pmax; its median (and range) over every triple of the N seeds (\`calib/curve_scatter.hpp\`)."
  echo
  echo "Columns: u(Pmax), the compression at 35 kN over the seeds; Bg, mean and sd over the seeds; top out,"
  echo "the mean height of the highest sphere top above the median surface (highest top in each 25 x 25 mm"
  echo "column); head, the mean number of spheres touching the head at the preload; early, the mean number"
  echo "of fractures before the load reaches 20 % of Pmax; porosity at preload, within 0.9 R to the head at"
  echo "the preload (the laboratory's measure). Each row's per-seed table, with the correlation of every"
  echo "descriptor with u(Pmax) and Bg, is in \`specimen-scatter/<row>/table.txt\` and its JSON; its figure"
  echo "(every seed's curve, and u(Pmax) against the top's protrusion) is \`scatter_${experiment}_anatomy.png\`"
  echo "there."
  echo
  echo "| row | preparation (one factor changed from packing-v3, the laboratory-like preparation stiffened in decades) | deviation from the mean curve, median (range) | u(Pmax) mm | Bg % | top out mm | head | early | porosity at preload |"
  echo "|---|---|---|---|---|---|---|---|---|"
} > "$tmp"

for row in "${rows[@]}"; do
  IFS='|' read -r name what options <<< "$row"
  dir=$out/specimen-scatter/$name
  mkdir -p "$dir"
  echo "== $name: $what" >&2
  # A run that fails (not quasi-static, say) fails its study; the row says so and the study goes on.
  # shellcheck disable=SC2086 # the options are words
  if "$ugm" scatter --experiment "$experiment" --seeds "$seeds" --vary both --db "$db" --out "$dir" --quiet $options \
       > "$dir/table.txt" 2> "$dir/errors.txt"; then
    echo "| $name | $what $(summarise "$dir/table.txt")" >> "$tmp"
    rm -f "$dir/errors.txt"
  else
    echo "| $name | $what | study failed: $(tail -1 "$dir/errors.txt" | sed 's/|/\\|/g') | | | | | | |" >> "$tmp"
  fi
done

# The paper loaded at 1 mm/s; the controlled head runs at 30-160 mm/s. Two seeds at each.
{
  echo
  echo "## Head speed: the paper's 1 mm/s against the controlled speed (laboratory-like specimens, seeds 1 and 2)"
  echo
  echo "| head speed | seed | u(Pmax) mm | Bg % | largest inertial number |"
  echo "|---|---|---|---|---|"
} >> "$tmp"
for speed in controlled 1; do
  for k in 1 2; do  # the two seeds side by side, one thread each
    # shellcheck disable=SC2086
    "$ugm" simulate --experiment "$experiment" --packing-seed $k --strength-seed $k --db "$db" --threads 1 --quiet --json \
      $( [ "$speed" = controlled ] || echo "--speed-mm-per-s $speed" ) > "$tmp.$speed.$k" &
  done
  wait
  for k in 1 2; do
    json=$(cat "$tmp.$speed.$k")
    rm -f "$tmp.$speed.$k"
    u=$(grep -o '"max_compression_mm":[^,]*' <<< "$json" | cut -d: -f2)
    bg=$(grep -o '"bg_percent":[^,]*' <<< "$json" | cut -d: -f2)
    inertial=$(grep -o '"max_inertial_number":[^,]*' <<< "$json" | cut -d: -f2)
    printf '| %s | %s | %.3f | %.2f | %.2e |\n' "$speed" "$k" "$u" "$bg" "$inertial" >> "$tmp"
  done
done

# Which of the two seeds carries a seed's deviation: the packing of each seed with the strengths of
# two others, and the other way round (the laboratory-like preparation).
{
  echo
  echo "## Packing or strengths: every seed's packing with other strength seeds (laboratory-like, seeds 1-4)"
  echo
  echo "| packing seed | strength seed | u(Pmax) mm | Bg % |"
  echo "|---|---|---|---|"
} >> "$tmp"
for pair in "1 1" "1 4" "2 2" "2 4" "4 4" "4 1" "4 2" "3 3" "3 4" "4 3"; do
  read -r packing strength <<< "$pair"
  json=$("$ugm" simulate --experiment "$experiment" --packing-seed "$packing" --strength-seed "$strength" --db "$db" --quiet --json)
  u=$(grep -o '"max_compression_mm":[^,]*' <<< "$json" | cut -d: -f2)
  bg=$(grep -o '"bg_percent":[^,]*' <<< "$json" | cut -d: -f2)
  printf '| %s | %s | %.3f | %.2f |\n' "$packing" "$strength" "$u" "$bg" >> "$tmp"
done

# Deposition time, each preparation alone, from an empty cache.
{
  echo
  echo "## Deposition time (packing seed 1, one thread, an empty cache)"
  echo
  echo "| preparation | depositions tried | wall s | porosity | top out mm | handed over at mm/s |"
  echo "|---|---|---|---|---|---|"
} >> "$tmp"
for row in "packing-v2|$legacy" "packing-v3|$v3" "laboratory|"; do
  IFS='|' read -r name options <<< "$row"
  cache=$(mktemp -d)
  # shellcheck disable=SC2086
  json=$("$ugm" prepare --experiment "$experiment" --packing-seed 1 --threads 1 --cache "$cache" --quiet --json $options)
  rm -rf "$cache"
  field() { grep -o "\"$1\":[^,}]*" <<< "$json" | cut -d: -f2; }
  printf '| %s | %s | %.1f | %.4f | %.2f | %.3f |\n' "$name" "$(field attempts)" "$(field wall_s)" "$(field porosity)" \
    "$(field top_protrusion_mm)" "$(field handover_rms_speed_mm_per_s)" >> "$tmp"
done
echo >> "$tmp"
echo "Machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores." >> "$tmp"
# The reading (written by hand from these tables and the dense specimens' measurements) is kept.
if [ -f "$report" ] && grep -q '^## Reading' "$report"; then
  echo >> "$tmp"
  sed -n '/^## Reading/,$p' "$report" >> "$tmp"
fi
mv "$tmp" "$report"
trap - EXIT
echo "wrote $report" >&2
