#include "calib/mpi_run_farm.hpp"

#include <mpi.h>
#include <sched.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <deque>
#include <exception>
#include <map>
#include <stdexcept>
#include <thread>

#include "core/number_text.hpp"
#include "io/run_message.hpp"

namespace ugm {

namespace {

enum Tag : int { hello = 1, task = 2, result = 3, heartbeat = 4, stop = 5 };
constexpr auto poll_pause = std::chrono::milliseconds(1);
constexpr auto heartbeat_period = std::chrono::milliseconds(1000);

// The one process-wide state here, as POSIX signal handling requires: mpirun's SIGTERM (a rank
// died, or the job was interrupted), read by rank 0's waiting loop.
volatile std::sig_atomic_t stop_signal = 0;
extern "C" void note_stop_signal(int signal) { stop_signal = signal; }

bool send_message(const nlohmann::json& j, int destination, int tag) {
  const std::vector<std::uint8_t> bytes = to_message(j);
  return MPI_SUCCESS == MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, destination, tag, MPI_COMM_WORLD);
}

void send_empty(int destination, int tag) { MPI_Send(nullptr, 0, MPI_BYTE, destination, tag, MPI_COMM_WORLD); }

// The message a probe found.
std::vector<std::uint8_t> receive_bytes(const MPI_Status& probed) {
  int count = 0;
  MPI_Get_count(&probed, MPI_BYTE, &count);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(count));
  MPI_Recv(bytes.data(), count, MPI_BYTE, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return bytes;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

int cores_this_process_may_use() {
  cpu_set_t mask;
  CPU_ZERO(&mask);
  if (sched_getaffinity(0, sizeof mask, &mask) == 0) return std::max(1, CPU_COUNT(&mask));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace

bool started_by_mpi_launcher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
    if (std::getenv(name)) return true;
  return false;
}

MpiSession::MpiSession(int& argc, char**& argv) {
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_MULTIPLE, &provided);
  thread_multiple_ = provided >= MPI_THREAD_MULTIPLE;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  // Errors are returned, not fatal: a send to a rank that is gone must not take rank 0 with it.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
  int on_node = 1, drivers_here = 0, driver = rank_ == 0 ? 1 : 0;
  MPI_Comm_size(node, &on_node);
  MPI_Allreduce(&driver, &drivers_here, 1, MPI_INT, MPI_SUM, node);
  MPI_Comm_free(&node);
  const int workers_here = std::max(1, on_node - drivers_here);
  const int node_cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  worker_threads_ = std::max(1, std::min(cores_this_process_may_use(), node_cores / workers_here));
  // OMP_NUM_THREADS is the user's own word on threads per process: it wins over the share.
  if (const char* omp = std::getenv("OMP_NUM_THREADS"); omp && std::atoi(omp) > 0) worker_threads_ = std::atoi(omp);
}

MpiSession::~MpiSession() {
  if (!abandoned_) MPI_Finalize();
}

MpiRunFarm::MpiRunFarm(const MpiSession& session, Settings settings) : settings_(std::move(settings)) {
  for (int r = 1; r < session.size(); ++r) {
    Worker w;
    w.rank = r;
    w.last_heard = std::chrono::steady_clock::now();
    workers_.push_back(w);
  }
  struct sigaction action = {};
  action.sa_handler = note_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGTERM, &action, nullptr);
  receive_hellos();
}

MpiRunFarm::~MpiRunFarm() {
  if (stopped()) return;  // the job is going down; the workers are stopped by mpirun
  drain_busy_workers();
  const bool finalize = !lost_a_worker();
  for (const Worker& w : workers_)
    if (!w.lost) send_message({{"finalize", finalize}}, w.rank, Tag::stop);
  if (settings_.say && runs_ > 0) {
    const double per_run = rank0_s_ / double(runs_), worker_per_run = worker_s_ / double(runs_);
    settings_.say("MPI: " + std::to_string(runs_) + " runs on " + std::to_string(workers_.size()) + " worker ranks; rank 0 spent " +
                  number_text(1e3 * per_run, 3) + " ms a run handing out and recording, transfers " +
                  number_text(1e3 * transfer_s_ / double(runs_), 3) + " ms a run beyond the workers' own " +
                  number_text(worker_per_run, 3) + " s; at this run length rank 0 keeps about " +
                  number_text(per_run > 0 ? worker_per_run / per_run : 0.0, 3) + " worker ranks busy");
  }
}

bool MpiRunFarm::stopped() const { return stop_signal != 0; }

bool MpiRunFarm::lost_a_worker() const {
  for (const Worker& w : workers_)
    if (w.lost) return true;
  return false;
}

void MpiRunFarm::receive_hellos() {
  std::size_t heard = 0;
  const auto start = std::chrono::steady_clock::now();
  while (heard < workers_.size()) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, Tag::hello, MPI_COMM_WORLD, &flag, &status);
    if (!flag) {
      if (stopped() || seconds_since(start) > settings_.lost_after_s)
        throw std::runtime_error("MPI: " + std::to_string(workers_.size() - heard) + " of " + std::to_string(workers_.size()) +
                                 " worker ranks did not announce themselves within " + number_text(settings_.lost_after_s) + " s");
      std::this_thread::sleep_for(poll_pause);
      continue;
    }
    const nlohmann::json j = from_message(receive_bytes(status));
    Worker& w = workers_.at(static_cast<std::size_t>(status.MPI_SOURCE - 1));
    w.host = j.at("host").get<std::string>();
    w.pid = j.at("pid").get<std::int64_t>();
    w.threads = j.at("threads").get<int>();
    w.heartbeats = j.at("heartbeats").get<bool>();
    w.last_heard = std::chrono::steady_clock::now();
    ++heard;
  }
}

void MpiRunFarm::drain_busy_workers() {
  for (;;) {
    bool owed = false;
    for (Worker& w : workers_) {
      if (!w.busy || w.lost) continue;
      if (w.heartbeats && seconds_since(w.last_heard) > settings_.lost_after_s) give_up(w, "sent nothing while its last run was owed");
      else owed = true;
    }
    if (!owed) return;
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (!flag) {
      std::this_thread::sleep_for(poll_pause);
      continue;
    }
    receive_bytes(status);  // the run's row was recorded as lost when the study stopped
    Worker& w = workers_.at(static_cast<std::size_t>(status.MPI_SOURCE - 1));
    w.last_heard = std::chrono::steady_clock::now();
    if (status.MPI_TAG == Tag::result) w.busy = false;
  }
}

void MpiRunFarm::give_up(Worker& w, const std::string& why) {
  w.lost = true;
  w.busy = false;
  if (settings_.say) settings_.say("MPI: worker rank " + std::to_string(w.rank) + " (pid " + std::to_string(w.pid) + " on " + w.host + ") " + why);
}

std::vector<RecordedRun> MpiRunFarm::simulate(RunDatabase& db, const std::vector<FarmTask>& tasks,
                                              const std::function<void(std::size_t, const RecordedRun&)>& landed) {
  struct InFlight {
    std::size_t task;
    std::int64_t run_id;
    RunOptions options;
    std::chrono::steady_clock::time_point sent;
  };
  std::deque<std::size_t> queue;
  for (std::size_t j = 0; j < tasks.size(); ++j) queue.push_back(j);
  std::map<int, InFlight> in_flight;  // by rank
  std::vector<RecordedRun> out(tasks.size());
  std::exception_ptr first_error;

  const auto lose_in_flight = [&](const std::string& why) {
    std::string ids;
    for (const auto& [rank, f] : in_flight) {
      db.fail_run(f.run_id, "lost: " + why + " while worker rank " + std::to_string(rank) + " simulated it");
      ids += (ids.empty() ? "" : ", ") + std::to_string(f.run_id);
    }
    return ids;
  };

  try {
    while ((!queue.empty() && !first_error) || !in_flight.empty()) {
      if (stopped()) {
        const std::size_t n = in_flight.size();
        const std::string ids = lose_in_flight("the MPI job was stopped (signal " + std::to_string(int(stop_signal)) + ")");
        in_flight.clear();
        throw std::runtime_error("MPI: the job was stopped (signal " + std::to_string(int(stop_signal)) + ": a rank died, or mpirun was interrupted); " +
                                 std::to_string(n) + " runs in flight recorded as lost" + (n ? " (run " + ids + ")" : std::string()) +
                                 "; every finished run is recorded, and the same command resumes the study");
      }
      // Hand out: every live idle worker gets the next run.
      for (Worker& w : workers_) {
        if (queue.empty() || first_error) break;
        if (w.lost || in_flight.count(w.rank)) continue;
        const auto t0 = std::chrono::steady_clock::now();
        const std::size_t j = queue.front();
        queue.pop_front();
        RunOptions o = tasks[j].options;
        if (o.threads <= 0) o.threads = w.threads;
        o.validate();
        const std::string key = simulation_key(*tasks[j].experiment, *tasks[j].parameters, o);
        const std::int64_t id = db.begin_run(*tasks[j].experiment, *tasks[j].parameters, o, key, o.threads, RunProcess{w.host, w.pid});
        nlohmann::json message = {{"run_id", id}, {"request", simulation_request_json(*tasks[j].experiment, *tasks[j].parameters, o)}};
        if (!send_message(message, w.rank, Tag::task)) {
          db.fail_run(id, "lost: worker rank " + std::to_string(w.rank) + " could not be reached");
          give_up(w, "could not be reached; its run goes to another rank");
          queue.push_front(j);
          continue;
        }
        in_flight[w.rank] = {j, id, o, std::chrono::steady_clock::now()};
        w.busy = true;
        w.last_heard = std::chrono::steady_clock::now();
        rank0_s_ += seconds_since(t0);
      }
      bool any_live = false;
      for (const Worker& w : workers_) any_live = any_live || !w.lost;
      if (!any_live)
        throw std::runtime_error("MPI: every worker rank is lost; every finished run is recorded, and the same command resumes the study");

      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
      if (!flag) {
        for (Worker& w : workers_) {
          const auto busy = in_flight.find(w.rank);
          if (w.lost || !w.heartbeats || busy == in_flight.end() || seconds_since(w.last_heard) <= settings_.lost_after_s) continue;
          const std::string silence = "sent nothing for " + number_text(seconds_since(w.last_heard), 3) + " s";
          db.fail_run(busy->second.run_id, "lost: worker rank " + std::to_string(w.rank) + " (pid " + std::to_string(w.pid) + " on " + w.host +
                                               ") " + silence + "; the run was handed to another rank");
          give_up(w, silence + "; its run " + std::to_string(busy->second.run_id) + " is recorded as lost and handed to another rank");
          queue.push_front(busy->second.task);
          in_flight.erase(busy);
        }
        std::this_thread::sleep_for(poll_pause);
        continue;
      }
      const std::vector<std::uint8_t> bytes = receive_bytes(status);
      Worker& w = workers_.at(static_cast<std::size_t>(status.MPI_SOURCE - 1));
      if (w.lost) continue;  // a worker given up stays given up; its run was handed out again
      w.last_heard = std::chrono::steady_clock::now();
      if (status.MPI_TAG != Tag::result) continue;  // a heartbeat
      const auto found = in_flight.find(w.rank);
      if (found == in_flight.end()) continue;
      const InFlight f = found->second;
      in_flight.erase(found);
      w.busy = false;
      const auto t0 = std::chrono::steady_clock::now();
      try {
        const nlohmann::json j = from_message(bytes);
        if (j.at("run_id").get<std::int64_t>() != f.run_id)
          throw std::runtime_error("MPI: worker rank " + std::to_string(w.rank) + " answered for run " + std::to_string(j.at("run_id").get<std::int64_t>()) +
                                   ", not run " + std::to_string(f.run_id));
        const double worker_s = j.at("elapsed_s").get<double>();
        worker_s_ += worker_s;
        transfer_s_ += std::max(0.0, seconds_since(f.sent) - worker_s);
        ++runs_;
        if (!j.at("ok").get<bool>()) {
          const std::string error = j.at("error").get<std::string>();
          db.fail_run(f.run_id, error);
          throw std::runtime_error(error);
        }
        RecordedRun r = record_simulated(db, f.run_id, run_result_from_json(j.at("result")), f.options);
        if (landed) landed(f.task, r);
        out[f.task] = std::move(r);
      } catch (...) {
        if (!first_error) first_error = std::current_exception();
      }
      rank0_s_ += seconds_since(t0);
    }
  } catch (const std::exception& error) {
    // Rank 0 could not go on (its database, a bad option): the runs out are lost, not left running;
    // their results are drained before the workers are stopped.
    lose_in_flight(std::string("the study stopped on rank 0 (") + error.what() + ")");
    throw;
  }
  if (first_error) std::rethrow_exception(first_error);
  return out;
}

int serve_runs(MpiSession& session) {
  send_message({{"host", this_host()}, {"pid", static_cast<std::int64_t>(getpid())}, {"threads", session.worker_threads()},
                {"heartbeats", session.heartbeats()}},
               0, Tag::hello);
  std::atomic<bool> done{false};
  std::thread beat;
  if (session.heartbeats())
    beat = std::thread([&] {
      while (!done) {
        send_empty(0, Tag::heartbeat);
        for (auto waited = std::chrono::milliseconds(0); waited < heartbeat_period && !done; waited += poll_pause * 10)
          std::this_thread::sleep_for(poll_pause * 10);
      }
    });
  for (;;) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (!flag) {
      std::this_thread::sleep_for(poll_pause);
      continue;
    }
    const std::vector<std::uint8_t> bytes = receive_bytes(status);
    if (status.MPI_TAG == Tag::stop) {
      // A rank that is gone would hold MPI_Finalize's wait for ever.
      if (!from_message(bytes).value("finalize", true)) session.abandon();
      break;
    }
    if (status.MPI_TAG != Tag::task) continue;
    const auto start = std::chrono::steady_clock::now();
    nlohmann::json reply;
    try {
      const nlohmann::json j = from_message(bytes);
      reply["run_id"] = j.at("run_id");
      const SimulationRequest request = simulation_request_from_json(j.at("request"));
      const RunResult r = ugm::simulate(request.experiment, request.parameters, request.options);
      reply["ok"] = true;
      reply["result"] = run_result_json(r);
    } catch (const std::exception& error) {
      reply["ok"] = false;
      reply["error"] = error.what();
    }
    reply["elapsed_s"] = seconds_since(start);
    send_message(reply, 0, Tag::result);
  }
  done = true;
  if (beat.joinable()) beat.join();
  return 0;
}

}  // namespace ugm
