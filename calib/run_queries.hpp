#pragma once
// Questions asked of the run database: filtered listings, scatter over seeds per parameter set,
// and read-only SQL. Every value a user gives reaches SQL as a bound parameter; column names come
// from a fixed list, never from the user's text.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calib/run_database.hpp"

namespace ugm {

struct ParameterRange {
  std::string name;  // one of E_GPa, sigma_w_MPa, cw, m, mu, mu_wall, nu
  double min, max;
};

// "E_GPa=40:50" or "cw=0.3" (a single value: min = max). Throws naming the text and what was expected.
ParameterRange parse_parameter_range(const std::string& text);

struct RunFilter {
  std::optional<std::string> experiment;
  std::optional<std::string> status;          // running, done, failed or interrupted
  std::optional<std::int64_t> packing_seed, strength_seed;
  std::optional<std::string> since, until;    // compared with started_at (ISO 8601 UTC, e.g. 2026-12-14)
  std::vector<ParameterRange> parameters;
  std::optional<std::int64_t> run_id;
  std::int64_t limit = 50;
};

struct RunRow {
  std::int64_t id = 0;
  std::string experiment_id, status, started_at, finished_at, error, code_version, physics_version, host;
  nlohmann::json parameters;
  std::int64_t packing_seed = 0, strength_seed = 0, threads = 0;
  std::optional<double> n_particles, porosity, bg_percent, n_fractured, peak_force_kN, compression_at_peak_mm,
      max_inertial_number, wall_s, steps, time_step_s;
  nlohmann::ordered_json to_json() const;
};

std::vector<RunRow> list_runs(RunDatabase& db, const RunFilter& filter);

// How long a run of this experiment takes: the (upper) median wall time of its last 20 done runs;
// none when none is recorded. For estimates and for the order in which runs are started.
std::optional<double> typical_wall_s(RunDatabase& db, const std::string& experiment_id);

// The loading branch of a recorded curve: compression (m) and force (N).
struct RecordedCurve {
  std::vector<double> compression_m, force_N;
  std::optional<double> force_at(double compression_m) const;
};
RecordedCurve recorded_curve(RunDatabase& db, std::int64_t run_id, bool loading_only = true);

struct Spread {
  std::size_t count = 0;
  double mean = 0, stddev = 0, min = 0, max = 0;
};
Spread spread_of(const std::vector<double>& values);

struct ScatterGroup {
  std::string experiment_id;
  nlohmann::json parameters;
  std::size_t runs = 0;
  std::vector<std::int64_t> packing_seeds, strength_seeds;
  Spread bg_percent;
  std::vector<double> at_compression_mm;
  std::vector<Spread> force_kN;  // at each at_compression_mm (runs that reach it)
  nlohmann::ordered_json to_json() const;
};

// `done` runs matching the filter, grouped by experiment and parameter set.
std::vector<ScatterGroup> scatter_runs(RunDatabase& db, RunFilter filter, const std::vector<double>& at_compression_mm);

struct QueryTable {
  std::vector<std::string> columns;
  std::vector<std::vector<nlohmann::json>> rows;
};

// What one query may cost: a recursive CTE can run forever or grow memory without end.
struct QueryLimits {
  double timeout_s = 30.0;
  std::size_t max_rows = 100000;
  int max_value_bytes = 10 * 1000 * 1000;  // one text or blob (SQLite's own limit is 1 GB)
};

// One read-only SELECT on a read-only connection with an authorizer that refuses everything but
// reading (so no ATTACH, PRAGMA or write of any kind; no fts3_tokenizer, which hands out process
// memory addresses), and no second statement. A query that runs past limits.timeout_s or returns
// more than limits.max_rows rows is stopped with an error stating the limit and its option.
QueryTable read_only_query(const std::filesystem::path& file, const std::string& sql, const QueryLimits& limits = {});

}  // namespace ugm
