#!/usr/bin/env bash
# Studies over MPI ranks (calib/mpi_run_farm.hpp), on a mini fit:
#   same                        mpirun -np 3 gives the fit and the run rows of the run without MPI
#   worker_killed_job_goes_on   a worker killed mid-run under --enable-recovery: its run is recorded
#                               as lost and handed to the other rank; the fit finishes, same result
#   worker_killed_job_stops     a worker killed under mpirun's default: the job stops, the runs in
#                               flight are recorded as lost by rank 0 or read as interrupted (when
#                               mpirun's SIGKILL came first), and the same command resumes
#                               the study to the same result; nothing finished is simulated again
#   reference                   the fit without MPI the others compare with (a CTest fixture)
# usage: mpi_test.sh MODE UGMCALIB MINI_EXPERIMENT MPIRUN WORK_DIR REFERENCE_DIR
set -u
mode=$1; cli=$2; mini=$3; mpirun=$4; work=$5; reference=$6
fail() { echo "FAIL ($mode): $*"; exit 1; }
# CI runs as root; Open MPI refuses root unless told (a no-op for other users).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
args=(fit --experiment data --start E=35 --start sigma_w=250 --seeds 2 --max-evals 10 --cache cache --quiet)
if [ "$mode" = reference ]; then
  rm -rf "$reference"; mkdir -p "$reference"; cd "$reference" || exit 1
  "$cli" synth --experiment "$mini" --out data --repetitions 3 --cache cache --quiet >/dev/null || fail "synth"
  "$cli" "${args[@]}" --db plain.sqlite --out plain >/dev/null 2>plain.err || { cat plain.err; fail "the fit without MPI"; }
  echo "the fit without MPI: $(sqlite3 plain.sqlite "SELECT count(*) FROM runs WHERE status = 'done'") runs"
  exit 0
fi
[ -e "$reference/plain/fit_mini_equal.json" ] || fail "no reference fit in $reference (the mpi.reference test makes it)"
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
cp -r "$reference/data" "$reference/cache" "$reference/plain" "$reference/plain.sqlite" . || fail "copying the reference"
sql() { sqlite3 "$1" "$2"; }
done_runs() { local n; n=$(sql "$1" "SELECT count(*) FROM runs WHERE status = 'done'" 2>/dev/null); echo "${n:-0}"; }

# The fit file, its lines in any order (the runs of a point begin in any order), less the wall
# time, the database's name and the run ids (a lost run's row takes an id): the runs are named by
# their keys as well.
fit_lines() { sed '/"optimum_run_ids": \[/,/\]/d; /"run_ids": \[/,/\]/d' "$1" | grep -v '"wall_s"\|"database"\|"study_id"' | sed 's/,$//' | sort; }
same_fit() {
  diff <(fit_lines plain/fit_mini_equal.json) <(fit_lines "$1/fit_mini_equal.json") >fit.diff || fail "the fit in $1 differs from the fit without MPI: $(head -20 fit.diff)"
}
# Every done run with its outputs, the curve, fractures and sieves to the bit, by simulation key;
# not the host, pid, threads or timing.
rows() {
  sql "$1" "SELECT simulation_key, experiment_id, experiment_files_sha256, parameters_json, packing_seed, strength_seed, options_json,
              physics_version, code_version, printf('%.17g %.17g %.17g %.17g', bg_percent, peak_force_N, compression_at_peak_m, max_inertial_number),
              steps, n_fractured, curve_points, fracture_points FROM runs WHERE status = 'done' ORDER BY simulation_key"
  sql "$1" "SELECT r.simulation_key, c.seq, printf('%.17g %.17g %.17g %.17g %.17g', c.compression_m, c.force_N, c.time_s, c.inertial_number,
              c.head_speed_m_per_s), c.fractured, c.unloading FROM run_curve c JOIN runs r ON r.id = c.run_id WHERE r.status = 'done' ORDER BY 1, 2"
  sql "$1" "SELECT r.simulation_key, f.seq, f.particle, f.contact, printf('%.17g %.17g', f.time_s, f.normal_force_N)
              FROM run_fractures f JOIN runs r ON r.id = f.run_id WHERE r.status = 'done' ORDER BY 1, 2"
  sql "$1" "SELECT r.simulation_key, s.class, printf('%.17g', s.retained_after_percent) FROM run_sieves s JOIN runs r ON r.id = s.run_id
              WHERE r.status = 'done' ORDER BY 1, 2"
}
same_rows() {
  diff <(rows plain.sqlite) <(rows "$1") >rows.diff || fail "the done runs of $1 differ from those without MPI: $(head -5 rows.diff)"
}
# Kills the worker rank of a run in flight once `after` runs are done in database $1; prints its pid.
kill_a_worker() {
  local db=$1 after=$2 pid=""
  for _ in $(seq 1 1200); do
    if [ "$(done_runs "$db")" -ge "$after" ]; then
      pid=$(sql "$db" "SELECT pid FROM runs WHERE status = 'running' ORDER BY id LIMIT 1" 2>/dev/null)
      [ -n "$pid" ] && break
    fi
    sleep 0.02
  done
  [ -n "$pid" ] || fail "no run in flight to kill a worker of"
  kill -9 "$pid"
  echo "$pid"
}

case $mode in
  same)
    "$mpirun" --oversubscribe -np 3 "$cli" "${args[@]}" --db mpi.sqlite --out mpi >/dev/null 2>mpi.err || { cat mpi.err; fail "mpirun -np 3 fit"; }
    grep -q "MPI: [0-9]* runs on 2 worker ranks" mpi.err || fail "rank 0 did not say how the runs went: $(cat mpi.err)"
    same_fit mpi
    same_rows mpi.sqlite
    workers=$(sql mpi.sqlite "SELECT count(DISTINCT pid) FROM runs")
    [ "$workers" -eq 2 ] || fail "the runs were simulated in $workers processes, not the 2 worker ranks"
    [ "$(sql mpi.sqlite "SELECT count(*) FROM runs WHERE pid = $$")" -eq 0 ] || fail "a run row names the test's own pid"
    echo "mpirun -np 3: same fit and the same $(done_runs mpi.sqlite) done runs as without MPI, simulated by 2 worker ranks"
    ;;
  worker_killed_job_goes_on)
    UGMCALIB_MPI_LOST_AFTER_S=2 "$mpirun" --enable-recovery --oversubscribe -np 3 "$cli" "${args[@]}" --db mpi.sqlite --out mpi >/dev/null 2>mpi.err &
    job=$!
    killed=$(kill_a_worker mpi.sqlite 6)
    wait $job || { cat mpi.err; fail "the fit did not finish after a worker was killed"; }
    grep -q "worker rank [12] (pid $killed on .*) sent nothing for .* is recorded as lost and handed to another rank" mpi.err ||
      fail "rank 0 did not report the lost worker $killed: $(cat mpi.err)"
    lost=$(sql mpi.sqlite "SELECT count(*) FROM runs WHERE status = 'failed' AND error LIKE 'lost: worker rank%' AND pid = $killed")
    [ "$lost" -eq 1 ] || fail "$lost runs of the killed worker recorded as lost, expected 1"
    [ "$(sql mpi.sqlite "SELECT count(*) FROM runs WHERE status = 'running'")" -eq 0 ] || fail "a run was left running"
    orphans=$(sql mpi.sqlite "SELECT count(*) FROM runs f WHERE f.status = 'failed' AND NOT EXISTS
                              (SELECT 1 FROM runs d WHERE d.simulation_key = f.simulation_key AND d.status = 'done')")
    [ "$orphans" -eq 0 ] || fail "$orphans lost runs were not simulated again"
    same_fit mpi
    same_rows mpi.sqlite
    echo "worker $killed killed: its run recorded as lost and simulated again on the other rank; same fit and runs as without MPI"
    ;;
  worker_killed_job_stops)
    "$mpirun" --oversubscribe -np 3 "$cli" "${args[@]}" --db mpi.sqlite --out mpi >/dev/null 2>mpi.err &
    job=$!
    killed=$(kill_a_worker mpi.sqlite 6)
    wait $job && fail "mpirun reported success after a worker was killed"
    [ -e mpi/fit_mini_equal.json ] && fail "the fit finished before its worker could be killed"
    # Rank 0 says which runs it recorded as lost, but mpirun may have closed its output by then:
    # the record is the promise, the message a courtesy.
    grep -q "runs in flight recorded as lost .*the same command resumes the study" mpi.err && said=", and said so" || said=""
    # mpirun sends SIGKILL at most odls_base_sigkill_timeout (1 s) after SIGTERM, and at once when
    # the other ranks' exits cut its wait short, so rank 0 records the runs in flight as lost only
    # when it is given the time; a row it could not record stays `running` with a dead process and
    # reads `interrupted`. Either way no run reads as running, and none is done with partial outputs.
    lost=$(sql mpi.sqlite "SELECT count(*) FROM runs WHERE status = 'failed' AND error LIKE 'lost: the MPI job was stopped%'")
    interrupted=$("$cli" runs list --db mpi.sqlite --limit 0 --status interrupted --json | grep -c '"status": "interrupted"')
    running=$("$cli" runs list --db mpi.sqlite --limit 0 --status running --json | grep -c '"status": "running"')
    [ "$running" -eq 0 ] || fail "$running runs read as running after the job stopped"
    [ $((lost + interrupted)) -ge 1 ] || fail "no run recorded as lost or shown as interrupted; the killed worker's run is missing"
    before=$(done_runs mpi.sqlite)
    "$cli" "${args[@]}" --db mpi.sqlite --out mpi >/dev/null 2>resume.err || { cat resume.err; fail "the resumed fit"; }
    field() { grep -o "\"$1\": [^,]*" "$2" | head -1 | sed 's/.*: //'; }
    total=$(field runs_simulated plain/fit_mini_equal.json)
    second=$(field runs_simulated mpi/fit_mini_equal.json)
    [ $((second + before)) -eq "$total" ] || fail "the resumed fit simulated $second runs; $before were recorded of $total"
    # The fit file counts the runs its second start simulated and reused: compare the rest.
    grep -v '"runs_simulated"\|"runs_reused"' plain/fit_mini_equal.json >plain/fit_mini_equal.tmp && mv plain/fit_mini_equal.tmp plain/fit_mini_equal.json
    grep -v '"runs_simulated"\|"runs_reused"' mpi/fit_mini_equal.json >mpi/fit_mini_equal.tmp && mv mpi/fit_mini_equal.tmp mpi/fit_mini_equal.json
    same_fit mpi
    same_rows mpi.sqlite
    echo "worker $killed killed: the job stopped with $lost runs recorded as lost$said, $interrupted left interrupted, and $before done; the same command resumed it to the same fit"
    ;;
  *) fail "unknown mode" ;;
esac
