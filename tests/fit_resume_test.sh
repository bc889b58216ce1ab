#!/usr/bin/env bash
# An interrupted fit, started again with the same arguments, reaches the same result and simulates
# only the runs that were missing.
# usage: fit_resume_test.sh UGMCALIB MINI_EXPERIMENT WORK_DIR
set -u
cli=$1; mini=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
"$cli" synth --experiment "$mini" --out data --repetitions 3 --cache cache --quiet >/dev/null || fail "synth"
args=(fit --experiment data --start E=35 --start sigma_w=250 --seeds 2 --max-evals 14 --cache cache --quiet)

# The reference: one fit, never interrupted, in its own database.
"$cli" "${args[@]}" --db whole.sqlite --out whole >/dev/null || fail "uninterrupted fit"

# The same fit, killed after some runs landed, then started again.
"$cli" "${args[@]}" --db resumed.sqlite --out resumed >/dev/null 2>&1 & pid=$!
for _ in $(seq 1 600); do
  n=$("$cli" runs sql --db resumed.sqlite "SELECT count(*) FROM runs WHERE status = 'done'" 2>/dev/null | tail -1)
  [ "${n:-0}" -ge 8 ] && break
  sleep 0.05
done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
[ -e resumed/fit_mini_equal.json ] && fail "the fit finished before it could be killed"
before=$("$cli" runs sql --db resumed.sqlite "SELECT count(*) FROM runs WHERE status = 'done'" | tail -1)
[ "$before" -ge 8 ] || fail "only $before runs landed before the kill"
"$cli" "${args[@]}" --db resumed.sqlite --out resumed >/dev/null || fail "resumed fit"

field() { grep -o "\"$1\": [^,]*" "$2" | head -1 | sed 's/.*: //'; }
total=$(field runs_simulated whole/fit_mini_equal.json)
second=$(field runs_simulated resumed/fit_mini_equal.json)
reused=$(field runs_reused resumed/fit_mini_equal.json)
[ "$reused" -ge "$before" ] || fail "the second start reused $reused runs, fewer than the $before recorded"
[ $((second + before)) -eq "$total" ] || fail "the second start simulated $second runs; $before were recorded of $total"
for key in objective E_GPa sigma_w_MPa cw; do
  a=$(grep -A1 "\"$key\"" whole/fit_mini_equal.json | head -2 | tr -d ' \n')
  b=$(grep -A1 "\"$key\"" resumed/fit_mini_equal.json | head -2 | tr -d ' \n')
  [ "$a" = "$b" ] || fail "$key differs: $a vs $b"
done
# The fit names its runs by key as well as by id: the optimum's runs of the uninterrupted fit are
# found in the other database, where their ids differ.
keys=$(sed -n '/"optimum_run_keys": \[/,/\]/p' whole/fit_mini_equal.json | grep -o '[0-9a-f]\{64\}')
[ "$(wc -w <<<"$keys")" -eq 2 ] || fail "expected 2 optimum run keys (2 seeds), found: $keys"
for key in $keys; do
  n=$("$cli" runs sql --db resumed.sqlite "SELECT count(*) FROM runs WHERE simulation_key = '$key' AND status = 'done'" | tail -1)
  [ "$n" -ge 1 ] || fail "optimum run $key of whole.sqlite is not in resumed.sqlite"
done
n_ids=$(sed -n '/"run_ids": \[/,/\]/p' whole/fit_mini_equal.json | grep -c '^ *[0-9]')
n_keys=$(sed -n '/"run_keys": \[/,/\]/p' whole/fit_mini_equal.json | grep -c '[0-9a-f]\{64\}')
[ "$n_ids" -eq "$n_keys" ] || fail "$n_ids run ids but $n_keys run keys"
echo "resumed: $before runs recorded before the kill, $second simulated after it, $total in the uninterrupted fit; same result"
