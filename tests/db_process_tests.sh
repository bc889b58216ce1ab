#!/usr/bin/env bash
# Run-database promises that need real processes.
# usage: db_process_tests.sh concurrent|sigkill|reuse|first_use_race|damaged|read_only|sql_limits UGMCALIB MINI_EXPERIMENT WORK_DIR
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
first_use_race)
  # Two processes whose first use creates the database at once, 20 times: both land their runs
  # (switching a new file to WAL used to fail one with "database is locked", 3 pairs in 17).
  "$cli" simulate --experiment "$mini" --db "$work/warm.sqlite" --cache "$work/cache" --quiet --threads 1 >/dev/null 2>&1 || fail "warm-up run"
  for i in $(seq 1 20); do
    "$cli" simulate --experiment "$mini" --db "$work/race$i.sqlite" --cache "$work/cache" --quiet --threads 1 >a.out 2>&1 & a=$!
    "$cli" simulate --experiment "$mini" --db "$work/race$i.sqlite" --cache "$work/cache" --quiet --threads 1 >b.out 2>&1 & b=$!
    wait $a || fail "pair $i, first process: $(cat a.out)"
    wait $b || fail "pair $i, second process: $(cat b.out)"
    n=$("$cli" runs sql --db "$work/race$i.sqlite" "SELECT count(*) FROM runs WHERE status = 'done'" | tail -1)
    [ "$n" = 2 ] || fail "pair $i: $n done runs, expected 2"
  done
  echo "20 racing pairs, every run landed" ;;
damaged)
  # A damaged file is refused by name; a reused run whose rows were lost is an error, never a result.
  "$cli" simulate --experiment "$mini" --db "$db" --cache "$work/cache" --quiet --threads 1 >/dev/null 2>&1 || fail "first run"
  cp "$db" "$work/rows.sqlite"
  sqlite3 "$work/rows.sqlite" "DELETE FROM run_curve WHERE seq >= 10" || fail "sqlite3 delete"
  "$cli" simulate --experiment "$mini" --db "$work/rows.sqlite" --cache "$work/cache" --out "$work/out_rows" --quiet > rows.out 2>&1 && fail "a run with lost curve rows was reused"
  grep -q "rows.sqlite: run 1 recorded [0-9]* curve rows but 10 are there" rows.out || fail "unexpected message: $(cat rows.out)"
  [ ! -e "$work/out_rows/curve.csv" ] || fail "a truncated curve.csv was written"
  pages=$(( $(stat -c %s "$db") / 4096 ))
  [ "$pages" -ge 4 ] || fail "database has only $pages pages"
  # Garbage over the last page (a leaf of the run's outputs): the b-tree no longer parses.
  head -c 4096 /dev/urandom | dd of="$db" bs=4096 seek=$((pages - 1)) conv=notrunc status=none
  "$cli" runs export --db "$db" > export.out 2>&1 && fail "runs export read a damaged file: $(head -c 300 export.out)"
  grep -q "runs.sqlite: the file is damaged (quick_check" export.out || fail "unexpected message: $(cat export.out)"
  "$cli" simulate --experiment "$mini" --db "$db" --cache "$work/cache" --out "$work/out" --quiet > sim.out 2>&1 && fail "simulate used a damaged file"
  grep -q "the file is damaged" sim.out || fail "unexpected message: $(cat sim.out)"
  [ ! -e "$work/out/curve.csv" ] || fail "a curve.csv was written from a damaged file"
  echo "damaged file and lost rows refused" ;;
read_only)
  # A database the user cannot write (a colleague's file): commands that read work, a command that
  # records says so. Root writes anything, so as root the reader is the unprivileged user nobody.
  "$cli" simulate --experiment "$mini" --db "$db" --cache "$work/cache" --quiet --threads 1 >/dev/null 2>&1 || fail "first run"
  if [ "$(id -u)" = 0 ]; then
    chmod 755 "$work"; as_reader=(setpriv --reuid=65534 --regid=65534 --clear-groups)
  else
    chmod a-w "$db" "$work"; as_reader=()
  fi
  "${as_reader[@]}" "$cli" runs list --db "$db" > list.out 2>&1 || fail "runs list on a read-only file: $(cat list.out)"
  grep -q "mini_equal" list.out || fail "runs list shows no run: $(cat list.out)"
  "${as_reader[@]}" "$cli" runs sql --db "$db" "SELECT count(*) FROM run_curve" > sql.out 2>&1 || fail "runs sql on a read-only file: $(cat sql.out)"
  "${as_reader[@]}" "$cli" runs export --db "$db" > export.out 2>&1 || fail "runs export on a read-only file: $(head -c 300 export.out)"
  "${as_reader[@]}" "$cli" simulate --experiment "$mini" --db "$db" --cache /tmp/ugmcalib-ro-cache-$$ --packing-seed 2 --quiet > sim.out 2>&1 && fail "simulate wrote to a read-only file"
  grep -q "the file is read-only, and this command records runs" sim.out || fail "unexpected message: $(cat sim.out)"
  rm -rf /tmp/ugmcalib-ro-cache-$$
  [ "$(id -u)" = 0 ] || chmod u+w "$db" "$work"
  echo "read-only file read; simulate refused by name" ;;
sql_limits)
  # A query that never ends, one that returns rows without end, and a function that leaks addresses.
  "$cli" simulate --experiment "$mini" --db "$db" --cache "$work/cache" --quiet --threads 1 >/dev/null 2>&1 || fail "first run"
  forever="WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM c) SELECT count(*) FROM c"
  start=$(date +%s)
  timeout 60 "$cli" runs sql --db "$db" --timeout 2 "$forever" > t.out 2>&1; rc=$?
  [ $rc -eq 1 ] || fail "endless query: exit $rc, expected 1: $(cat t.out)"
  [ $(( $(date +%s) - start )) -lt 20 ] || fail "the 2 s deadline took $(( $(date +%s) - start )) s"
  grep -q "stopped after 2 s, the time limit (--timeout" t.out || fail "unexpected message: $(cat t.out)"
  timeout 60 "$cli" runs sql --db "$db" "WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM c) SELECT x FROM c" > r.out 2>&1; rc=$?
  [ $rc -eq 1 ] || fail "endless rows: exit $rc, expected 1: $(head -c 300 r.out)"
  grep -q "more than 100000 rows, the row limit (--limit" r.out || fail "unexpected message: $(head -c 300 r.out)"
  "$cli" runs sql --db "$db" --limit 5 "WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM c LIMIT 5) SELECT x FROM c" > ok.out 2>&1 || fail "5 rows under --limit 5: $(cat ok.out)"
  "$cli" runs sql --db "$db" "SELECT fts3_tokenizer('simple')" > f.out 2>&1 && fail "fts3_tokenizer ran: $(cat f.out)"
  grep -q "refused" f.out || fail "unexpected message: $(cat f.out)"
  echo "deadline, row limit and fts3_tokenizer hold" ;;
*) fail "unknown mode $mode" ;;
esac
