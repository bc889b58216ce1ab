#!/usr/bin/env bash
# A run too fast to be quasi-static (largest inertial number after the preload above 1e-3) is
# recorded as failed with that diagnosis, and a second call simulates again rather than reusing it.
# usage: not_quasi_static_test.sh UGMCALIB MINI_EXPERIMENT WORK_DIR
set -u
cli=$1; mini=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
for attempt in 1 2; do
  "$cli" simulate --experiment "$mini" --db runs.sqlite --cache cache --speed-mm-per-s 1000 --threads 1 --quiet --out out > run$attempt.out 2>&1 &&
    fail "a 1000 mm/s run was accepted: $(cat run$attempt.out)"
  grep -q "recorded as failed: not quasi-static: the largest inertial number after the preload is .*, above 0.001" run$attempt.out ||
    fail "unexpected message: $(cat run$attempt.out)"
done
[ ! -e out/curve.csv ] || fail "curve.csv written for a failed run"
done_runs=$("$cli" runs sql --db runs.sqlite "SELECT count(*) FROM runs WHERE status = 'done'" | tail -1)
failed_runs=$("$cli" runs sql --db runs.sqlite "SELECT count(*) FROM runs WHERE status = 'failed' AND error LIKE 'not quasi-static%'" | tail -1)
[ "$done_runs" = 0 ] && [ "$failed_runs" = 2 ] || fail "expected 0 done and 2 failed runs, found $done_runs and $failed_runs"
echo "both attempts recorded as failed, none reused"
