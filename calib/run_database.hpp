#pragma once
// The run database: every simulation recorded in SQLite (the embedded default) with what is needed
// to reproduce it, and the studies (calibrations, validations, scatter studies) linked to the runs
// they used. Schema in calib/README.md; versioned by PRAGMA user_version with forward migrations.
//
// The promise: nothing recorded is lost or silently changed. A run row is inserted as `running`
// before the simulation starts and turned into `done` together with all of its outputs in one
// transaction, so a killed process leaves at most a `running` row (shown as interrupted when its
// process is gone), never a `done` row with partial outputs. Rows are never updated after `done`
// or `failed`, and never deleted by ugmcalib.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calib/sqlite_handle.hpp"
#include "io/simulation.hpp"

namespace ugm {

inline constexpr int run_database_schema_version = 4;

// The process a run is simulated in, as its row records it.
struct RunProcess {
  std::string host;
  std::int64_t pid = 0;
};

// --db, else $UGMCALIB_DB, else ugmcalib-runs.sqlite in the current directory.
std::filesystem::path default_run_database_path(const std::string& given);

class RunDatabase {
 public:
  // read_write opens (creating if absent) and migrates forward to the current schema; read_only
  // opens an existing file for commands that only read (a colleague's file, an archive), writes
  // nothing and never migrates. Both refuse a file that is not an SQLite database, one that fails
  // PRAGMA quick_check, and one whose schema is newer than this build knows, naming the file;
  // read_write also refuses a file it cannot write, saying the command records runs.
  enum class Access { read_write, read_only };
  explicit RunDatabase(const std::filesystem::path& file, Access access = Access::read_write);
  // For the migration test: a new database at an older schema version.
  static void create_at_version(const std::filesystem::path& file, int version);
  static int schema_version_of(const std::filesystem::path& file);

  const std::filesystem::path& file() const { return file_; }
  SqliteConnection& connection() { return db_; }

  std::optional<std::int64_t> find_done(const std::string& simulation_key);
  // `process` is where the simulation runs (host and pid, for the interrupted status): this process
  // unless given, an MPI worker rank's otherwise.
  std::int64_t begin_run(const Experiment& experiment, const ModelParameters& parameters, const RunOptions& options,
                         const std::string& simulation_key, int threads, const std::optional<RunProcess>& process = std::nullopt);
  void finish_run(std::int64_t run_id, const RunResult& result);
  void fail_run(std::int64_t run_id, const std::string& error);
  RunResult load_result(std::int64_t run_id);
  // The simulation keys of runs, in the order given: a result names its runs by id and key, so
  // they can be found in any database that holds them, not only in the file that made them.
  std::vector<std::string> simulation_keys(const std::vector<std::int64_t>& run_ids);

  std::int64_t begin_study(const std::string& kind, const std::string& experiment_id, const nlohmann::json& arguments);
  void link_study_run(std::int64_t study_id, std::int64_t run_id, const std::string& role);
  void finish_study(std::int64_t study_id, const std::string& status, const nlohmann::json& result);

 private:
  std::filesystem::path file_;
  SqliteConnection db_;
};

// The status a user should see: `running` rows whose process is gone (same host, pid not alive)
// read `interrupted`.
std::string effective_status(const std::string& status, const std::string& host, std::int64_t pid);
std::string this_host();

}  // namespace ugm
