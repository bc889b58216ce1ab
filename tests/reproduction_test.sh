#!/usr/bin/env bash
# `ugmcalib report reproduction` on two small synthetic experiments (one gradation at two loads):
# every finding of MODEL.md §10 gets a row with a measured value and a verdict, the four figures
# are written with their data and scripts, and asked again it simulates nothing.
# usage: reproduction_test.sh UGMCALIB FIXTURES_DIR WORK_DIR
set -u
cli=$1; fixtures=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
"$cli" synth --experiment "$fixtures/mini_equal" --out low --repetitions 2 --cache cache --quiet >/dev/null || fail "synth mini_equal"
"$cli" synth --experiment "$fixtures/mini_crush" --out high --repetitions 2 --cache cache --quiet >/dev/null || fail "synth mini_crush"
"$cli" fit --experiment high --fit E,sigma_w --seeds 2 --max-evals 0 --cache cache --db runs.sqlite --out fit --quiet >/dev/null ||
  fail "fit --max-evals 0"
args=(report reproduction --params fit/fit_mini_crush.json --experiment low --experiment high --seeds 2 --sensitivity-seeds 2
      --scatter-seeds 2 --no-paper-rate --cache cache --db runs.sqlite --out out --quiet)
"$cli" "${args[@]}" > first.txt || fail "report reproduction"
md=out/paper-reproduction.md
[ -s "$md" ] && [ -s out/paper-reproduction.json ] || fail "no report"
rows=$(grep -c '^| [0-9][0-9]* | ' "$md")
[ "$rows" -eq 15 ] || fail "the report has $rows finding rows, expected 15 (MODEL.md §10)"
# Every row has a measured value and a verdict.
if grep '^| [0-9][0-9]* | ' "$md" | awk -F' \\| ' '{ if ($3 == "" || $4 == "" || $4 == " |") bad = 1 } END { exit !bad }'; then
  fail "a finding row lacks its measured value or verdict"
fi
for row in "Bg roughly doubles" "E controls the initial stiffness" "Seed scatter of Bg falls" "mostly near the top"; do
  grep "$row" "$md" | grep -qE '\| (yes|no|partly)' || fail "row '$row' has no verdict: $(grep "$row" "$md")"
done
grep "Dense breaks much less" "$md" | grep -q "not tested" || fail "with one gradation the dense row must say it is not tested"
for fig in curves bg_load bg_scatter_m fractures; do
  for ext in png csv gp; do [ -s "out/paper-reproduction_$fig.$ext" ] || fail "missing out/paper-reproduction_$fig.$ext"; done
done
field() { grep -o "\"$1\": [^,]*" "$2" | tail -1 | sed 's/.*: //'; }
first=$(field runs_simulated out/paper-reproduction.json)
[ "$first" -gt 0 ] || fail "the first report simulated nothing"
cp "$md" first.md
"$cli" "${args[@]}" > second.txt || fail "second report"
second=$(field runs_simulated out/paper-reproduction.json)
[ "$second" -eq 0 ] || fail "a repeated report simulated $second runs"
diff <(grep '^| [0-9]' first.md) <(grep '^| [0-9]' "$md") >/dev/null || fail "the findings changed on the second call"
echo "report reproduction: $rows findings, $first runs simulated, then 0; $(tail -1 first.txt)"
