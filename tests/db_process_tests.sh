#!/usr/bin/env bash
# Run-database promises that need real processes.
# usage: db_process_tests.sh concurrent|sigkill|reuse UGMCALIB MINI_EXPERIMENT WORK_DIR
set -u
mode=$1; cli=$2; mini=$3; work=$4
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
db=$work/runs.sqlite
fail() { echo "FAIL: $*"; exit 1; }

case $mode in
concurrent)
  # Two processes simulating into one database at the same time both land their runs.
  "$cli" simulate --experiment "$mini" --db "$db" --cache "$work/cache1" --packing-seed 1 --quiet --threads 1 >a.out 2>&1 & a=$!
  "$cli" simulate --experiment "$mini" --db "$db" --cache "$work/cache2" --packing-seed 2 --quiet --threads 1 >b.out 2>&1 & b=$!
  wait $a || fail "first process: $(cat a.out)"
  wait $b || fail "second process: $(cat b.out)"
  done_runs=$("$cli" runs sql --db "$db" "SELECT count(*) FROM runs WHERE status = 'done'" | tail -1)
  [ "$done_runs" = 2 ] || fail "expected 2 done runs, found $done_runs"
  curves=$("$cli" runs sql --db "$db" "SELECT count(DISTINCT run_id) FROM run_curve" | tail -1)
  [ "$curves" = 2 ] || fail "expected curves of 2 runs, found $curves"
  echo "both runs landed" ;;
sigkill)
  # A simulation killed midway leaves a `running` row shown as interrupted, never a `done` one.
  "$cli" simulate --experiment "$mini" --db "$db" --cache "$work/cache" --speed-mm-per-s 0.5 --quiet --threads 1 >k.out 2>&1 & pid=$!
  for _ in $(seq 1 300); do
    n=$("$cli" runs sql --db "$db" "SELECT count(*) FROM runs WHERE status = 'running'" 2>/dev/null | tail -1)
    [ "$n" = 1 ] && break
    sleep 0.1
  done
  [ "${n:-0}" = 1 ] || fail "no running row appeared"
  sleep 1
  kill -9 $pid; wait $pid 2>/dev/null
  list=$("$cli" runs list --db "$db")
  grep -q interrupted <<<"$list" || fail "killed run not shown as interrupted: $list"
  done_runs=$("$cli" runs sql --db "$db" "SELECT count(*) FROM runs WHERE status = 'done'" | tail -1)
  [ "$done_runs" = 0 ] || fail "a killed run left a done row"
  points=$("$cli" runs sql --db "$db" "SELECT count(*) FROM run_curve" | tail -1)
  [ "$points" = 0 ] || fail "a killed run left $points curve points"
  interrupted=$("$cli" runs list --db "$db" --status interrupted --json | grep -c '"status": "interrupted"')
  [ "$interrupted" = 1 ] || fail "--status interrupted lists $interrupted runs"
  echo "killed run shown as interrupted" ;;
reuse)
  # The second identical simulate answers from the database in well under a second.
  "$cli" simulate --experiment "$mini" --db "$db" --cache "$work/cache" --quiet --json >first.json || fail "first run"
  start=$(date +%s%N)
  "$cli" simulate --experiment "$mini" --db "$db" --cache "$work/cache" --json >second.json 2>second.err || fail "second run"
  elapsed_ms=$(( ($(date +%s%N) - start) / 1000000 ))
  grep -q "reused run 1" second.err || fail "second run not reused: $(cat second.err)"
  grep -q '"reused":true' second.json || fail "summary does not say reused"
  [ "$elapsed_ms" -lt 1000 ] || fail "reuse took $elapsed_ms ms"
  # same outputs: the summaries agree apart from the reuse flag
  [ "$(sed 's/"reused":[a-z]*//' first.json)" = "$(sed 's/"reused":[a-z]*//' second.json)" ] || fail "reused result differs"
  "$cli" simulate --experiment "$mini" --db "$db" --cache "$work/cache" --fresh --quiet >/dev/null || fail "fresh run"
  runs=$("$cli" runs sql --db "$db" "SELECT count(*) FROM runs" | tail -1)
  [ "$runs" = 2 ] || fail "--fresh did not simulate again ($runs runs)"
  echo "reused in $elapsed_ms ms" ;;
*) fail "unknown mode $mode" ;;
esac
