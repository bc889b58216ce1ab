#!/usr/bin/env bash
# scripts/parameter_sensitivity.sh on a small experiment: a softer E compresses the same seeds
# more, the measured repetitions' u(Pmax) is printed beside it, and a change without a value is
# refused by name.
# usage: parameter_sensitivity_test.sh UGMCALIB SOURCE_DIR MINI_CRUSH_EXPERIMENT WORK_DIR
set -u
cli=$1; src=$2; mini=$3; work=$4
rm -rf "$work"; mkdir -p "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
"$cli" synth --experiment "$mini" --out "$work/data" --repetitions 2 --cache "$work/cache" --quiet >/dev/null || fail "synth"
export UGMCALIB=$cli UGMCALIB_DB=$work/runs.sqlite UGMCALIB_CACHE=$work/cache
bash "$src/scripts/parameter_sensitivity.sh" "$work/data" 2 E_GPa=20 > "$work/table.txt" 2>&1 || fail "the script: $(cat "$work/table.txt")"
cat "$work/table.txt"
grep -qE "^measured u\(Pmax\) of the repetitions \(mm\): [0-9.]+ [0-9.]+ $" "$work/table.txt" || fail "no measured u(Pmax) of the 2 repetitions"
grep -qE "^Table 3 +0\.000 " "$work/table.txt" || fail "no base row"
du=$(awk '$1 == "E_GPa=20" { print $2 }' "$work/table.txt")
[ -n "$du" ] || fail "no row for E_GPa=20"
awk -v d="$du" 'BEGIN { exit !(d > 0) }' || fail "E 20 GPa should compress more than 45 GPa on the same seeds, got $du mm"
bash "$src/scripts/parameter_sensitivity.sh" "$work/data" 2 cw > "$work/bad.txt" 2>&1 && fail "a change without a value was accepted"
grep -q "'cw': expected NAME=VALUE" "$work/bad.txt" || fail "no message naming the bad change: $(cat "$work/bad.txt")"
echo "parameter sensitivity: ok"
