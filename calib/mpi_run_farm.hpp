#pragma once
// A study's runs spread over MPI ranks (`mpirun -np N ugmcalib fit ...`): rank 0 drives the study
// and owns the run database; ranks 1..N-1 simulate the runs it hands out and send the results back,
// and rank 0 records them exactly as it records a run of its own (calib/recorded_simulation.hpp).
//
// Hand-out is dynamic: a rank gets its next run when its last one lands, so runs of different
// lengths keep every rank busy. Waiting is passive on both sides (a probe, then a millisecond's
// sleep), so the rank that drives does not take a core from a worker.
//
// A worker that dies: its runs in flight are recorded as failed ("lost: ..."), never left as done
// with partial outputs. Under Open MPI's default, mpirun then stops the job; rank 0 hears SIGTERM,
// records the lost runs, and exits saying the same command resumes the study (every finished run is
// recorded and is reused). Under `mpirun --enable-recovery` the job goes on: a worker that sends no
// heartbeat for lost_after_s is given up, and its run is handed to another rank.
//
// Messages are CBOR (io/run_message.hpp); a run's simulation key is checked on both sides.

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "calib/run_farm.hpp"

namespace ugm {

// True when this process was started by an MPI launcher (mpirun, srun: Open MPI's, PMI's or PMIx's
// variables are set). Only then is MPI initialised, so a plain start is unchanged.
bool started_by_mpi_launcher();

class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  // A worker's threads when --threads is not given: its share of the cores it may use on its node
  // (its affinity mask, divided among the worker ranks there; rank 0 waits passively, uses none),
  // or OMP_NUM_THREADS when set.
  int worker_threads() const { return worker_threads_; }
  bool heartbeats() const { return thread_multiple_; }
  // After the job was stopped, MPI_Finalize would wait for ranks that are gone: skip it.
  void abandon() { abandoned_ = true; }

 private:
  int rank_ = 0, size_ = 1, worker_threads_ = 1;
  bool thread_multiple_ = false, abandoned_ = false;
};

// Rank 0's side.
class MpiRunFarm final : public RunFarm {
 public:
  struct Settings {
    double lost_after_s = 60.0;                 // no heartbeat for this long: the worker is gone
    std::function<void(const std::string&)> say;  // lost workers, the hand-out summary; may be empty
  };
  MpiRunFarm(const MpiSession& session, Settings settings);
  ~MpiRunFarm() override;  // tells the workers to stop, and says what the hand-out cost

  std::vector<RecordedRun> simulate(RunDatabase& db, const std::vector<FarmTask>& tasks,
                                    const std::function<void(std::size_t, const RecordedRun&)>& landed) override;
  // True once the job was stopped (SIGTERM from mpirun): the command's error says so, and
  // MPI_Finalize must be skipped.
  bool stopped() const;
  // True once a worker was given up: MPI_Finalize would wait for it, so every rank skips it.
  bool lost_a_worker() const;

 private:
  struct Worker {
    int rank = 0;
    std::string host;
    std::int64_t pid = 0;
    int threads = 1;
    bool heartbeats = false, lost = false;
    bool busy = false;  // a run handed out and not landed, across calls: drained before the stop
    std::chrono::steady_clock::time_point last_heard;
  };
  void receive_hellos();
  void give_up(Worker& worker, const std::string& why);
  // Waits for the results still owed (a study that stopped on an error leaves runs out), so that
  // no worker blocks sending one to a rank 0 that has stopped listening.
  void drain_busy_workers();

  Settings settings_;
  std::vector<Worker> workers_;  // index = rank - 1
  // What the hand-out costs, for the summary: rank 0's own time per run (begin, encode, record),
  // and the round trip beyond the worker's own time.
  std::int64_t runs_ = 0;
  double rank0_s_ = 0.0, transfer_s_ = 0.0, worker_s_ = 0.0;
};

// A worker rank's whole life: announce itself, simulate what rank 0 hands out, until told to stop.
// Returns the process's exit status.
int serve_runs(MpiSession& session);

}  // namespace ugm
