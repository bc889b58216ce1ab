#include "calib/run_queries.hpp"

#include <chrono>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>

#include <gsl/gsl_statistics_double.h>

#include "calib/measured_band.hpp"
#include "core/model_registry.hpp"
#include "core/number_text.hpp"
#include "core/units.hpp"

namespace ugm {

namespace {

// A parameter of the registry's table, by its exact name (the only text that reaches the SQL, and
// only from the table); nullptr otherwise.
const ParameterDeclaration* recorded_parameter(const std::string& name) {
  const ParameterDeclaration* d = builtin_model_registry().find_parameter(name);
  return d && d->name == name ? d : nullptr;
}

// Its recorded value: a run's parameters_json holds the base model's parameters always and a
// variant's own parameters where they differ from their defaults.
std::string recorded_value_sql(const ParameterDeclaration& d) {
  char fallback[40];
  std::snprintf(fallback, sizeof fallback, "%.17g", d.default_value);
  return "COALESCE(json_extract(parameters_json, '$." + d.name + "'), " + fallback + ")";
}

double parse_double(const std::string& text, const std::string& whole) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v))
    throw std::invalid_argument("--param '" + whole + "': '" + text + "' is not a number; expected NAME=VALUE or NAME=MIN:MAX");
  return v;
}

std::optional<double> optional_real(const Statement& s, int c) {
  if (s.is_null(c)) return std::nullopt;
  return s.real(c);
}

}  // namespace

ParameterRange parse_parameter_range(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw std::invalid_argument("--param '" + text + "': expected NAME=VALUE or NAME=MIN:MAX");
  ParameterRange r;
  r.name = text.substr(0, eq);
  if (!recorded_parameter(r.name))
    throw std::invalid_argument("--param '" + text + "': unknown parameter '" + r.name + "'; expected one of " +
                                builtin_model_registry().parameter_names_text());
  const std::string value = text.substr(eq + 1);
  const auto colon = value.find(':');
  if (colon == std::string::npos) {
    r.min = r.max = parse_double(value, text);
  } else {
    r.min = parse_double(value.substr(0, colon), text);
    r.max = parse_double(value.substr(colon + 1), text);
  }
  if (r.min > r.max) throw std::invalid_argument("--param '" + text + "': minimum above maximum");
  return r;
}

nlohmann::ordered_json RunRow::to_json() const {
  auto opt = [](const std::optional<double>& v) { return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr); };
  return {{"id", id},
          {"experiment", experiment_id},
          {"status", status},
          {"started_at", started_at},
          {"finished_at", finished_at},
          {"parameters", parameters},
          {"packing_seed", packing_seed},
          {"strength_seed", strength_seed},
          {"n_particles", opt(n_particles)},
          {"porosity", opt(porosity)},
          {"bg_percent", opt(bg_percent)},
          {"n_fractured", opt(n_fractured)},
          {"peak_force_kN", opt(peak_force_kN)},
          {"max_compression_mm", opt(compression_at_peak_mm)},
          {"max_inertial_number", opt(max_inertial_number)},
          {"steps", opt(steps)},
          {"time_step_s", opt(time_step_s)},
          {"wall_s", opt(wall_s)},
          {"threads", threads},
          {"host", host},
          {"code_version", code_version},
          {"physics_version", physics_version},
          {"error", error.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(error)}};
}

std::optional<double> typical_wall_s(RunDatabase& db, const std::string& experiment_id) {
  RunFilter filter;
  filter.experiment = experiment_id;
  filter.status = "done";
  filter.limit = 20;
  std::vector<double> walls;
  for (const RunRow& r : list_runs(db, filter))
    if (r.wall_s) walls.push_back(*r.wall_s);
  if (walls.empty()) return std::nullopt;
  std::sort(walls.begin(), walls.end());
  return walls[walls.size() / 2];
}

std::vector<RunRow> list_runs(RunDatabase& db, const RunFilter& f) {
  std::string sql =
      "SELECT id, experiment_id, status, started_at, coalesce(finished_at, ''), coalesce(error, ''), code_version, physics_version, "
      "host, pid, parameters_json, packing_seed, strength_seed, threads, n_particles, porosity, bg_percent, n_fractured, "
      "peak_force_kN, compression_at_peak_mm, max_inertial_number, wall_s, steps, time_step_s FROM runs WHERE 1";
  int n = 0;
  std::vector<std::function<void(Statement&)>> binds;
  auto add = [&](const std::string& condition, auto value) {
    ++n;
    std::string c = condition;
    c.replace(c.find('?'), 1, "?" + std::to_string(n));
    sql += " AND " + c;
    binds.push_back([n, value](Statement& s) { s.bind(n, value); });
  };
  if (f.run_id) add("id = ?", *f.run_id);
  if (f.experiment) add("experiment_id = ?", *f.experiment);
  const bool want_interrupted = f.status && *f.status == "interrupted";
  if (f.status) {
    if (*f.status != "running" && *f.status != "done" && *f.status != "failed" && !want_interrupted)
      throw std::invalid_argument("--status '" + *f.status + "': expected running, done, failed or interrupted");
    add("status = ?", want_interrupted ? std::string("running") : *f.status);
  }
  if (f.packing_seed) add("packing_seed = ?", *f.packing_seed);
  if (f.strength_seed) add("strength_seed = ?", *f.strength_seed);
  if (f.since) add("started_at >= ?", *f.since);
  if (f.until) add("started_at < ?", *f.until);
  for (const ParameterRange& r : f.parameters) {
    const ParameterDeclaration* d = recorded_parameter(r.name);
    if (!d) throw std::invalid_argument("unknown parameter " + r.name);
    // A relative tolerance so that 0.3 given on the command line matches the 0.3 recorded.
    const double slack = 1e-12 * std::max(std::abs(r.min), std::abs(r.max));
    add(recorded_value_sql(*d) + " >= ?", r.min - slack);
    add(recorded_value_sql(*d) + " <= ?", r.max + slack);
  }
  sql += " ORDER BY id DESC LIMIT ?" + std::to_string(n + 1);
  Statement s = db.connection().prepare(sql);
  for (auto& b : binds) b(s);
  s.bind(n + 1, f.limit > 0 ? f.limit : std::int64_t{-1});
  std::vector<RunRow> rows;
  while (s.step()) {
    RunRow r;
    r.id = s.integer(0);
    r.experiment_id = s.text(1);
    r.started_at = s.text(3);
    r.finished_at = s.text(4);
    r.error = s.text(5);
    r.code_version = s.text(6);
    r.physics_version = s.text(7);
    r.host = s.text(8);
    r.status = effective_status(s.text(2), r.host, s.integer(9));
    r.parameters = nlohmann::json::parse(s.text(10));
    r.packing_seed = s.integer(11);
    r.strength_seed = s.integer(12);
    r.threads = s.integer(13);
    r.n_particles = optional_real(s, 14);
    r.porosity = optional_real(s, 15);
    r.bg_percent = optional_real(s, 16);
    r.n_fractured = optional_real(s, 17);
    r.peak_force_kN = optional_real(s, 18);
    r.compression_at_peak_mm = optional_real(s, 19);
    r.max_inertial_number = optional_real(s, 20);
    r.wall_s = optional_real(s, 21);
    r.steps = optional_real(s, 22);
    r.time_step_s = optional_real(s, 23);
    if (f.status && (*f.status == "running" || want_interrupted) && r.status != *f.status) continue;
    rows.push_back(std::move(r));
  }
  return rows;
}

std::optional<double> RecordedCurve::force_at(double u) const { return value_at_first_reach(compression_m, force_N, u); }

RecordedCurve recorded_curve(RunDatabase& db, std::int64_t run_id, bool loading_only) {
  Statement s = db.connection().prepare("SELECT compression_m, force_N FROM run_curve WHERE run_id = ?1" +
                                        std::string(loading_only ? " AND unloading = 0" : "") + " ORDER BY seq");
  s.bind(1, run_id);
  RecordedCurve c;
  while (s.step()) c.compression_m.push_back(s.real(0)), c.force_N.push_back(s.real(1));
  return c;
}

Spread spread_of(const std::vector<double>& v) {
  Spread s;
  s.count = v.size();
  if (v.empty()) return s;
  s.mean = gsl_stats_mean(v.data(), 1, v.size());
  s.stddev = v.size() > 1 ? gsl_stats_sd_m(v.data(), 1, v.size(), s.mean) : 0.0;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

nlohmann::ordered_json ScatterGroup::to_json() const {
  auto spread = [](const Spread& s) {
    return nlohmann::ordered_json{{"count", s.count}, {"mean", s.mean}, {"stddev", s.stddev}, {"min", s.min}, {"max", s.max}};
  };
  nlohmann::ordered_json forces = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < at_compression_mm.size(); ++k)
    forces.push_back({{"compression_mm", at_compression_mm[k]}, {"force_kN", spread(force_kN[k])}});
  return {{"experiment", experiment_id}, {"parameters", parameters}, {"runs", runs}, {"packing_seeds", packing_seeds},
          {"strength_seeds", strength_seeds}, {"bg_percent", spread(bg_percent)}, {"force_at", forces}};
}

std::vector<ScatterGroup> scatter_runs(RunDatabase& db, RunFilter filter, const std::vector<double>& at_mm) {
  filter.status = "done";
  std::vector<RunRow> rows = list_runs(db, filter);
  std::reverse(rows.begin(), rows.end());  // oldest first
  std::vector<ScatterGroup> groups;
  std::vector<std::vector<double>> bg;
  std::vector<std::vector<std::vector<double>>> forces;
  for (const RunRow& r : rows) {
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const ScatterGroup& g) { return g.experiment_id == r.experiment_id && g.parameters == r.parameters; });
    std::size_t g = static_cast<std::size_t>(it - groups.begin());
    if (it == groups.end()) {
      groups.push_back({r.experiment_id, r.parameters, 0, {}, {}, {}, at_mm, {}});
      bg.emplace_back();
      forces.emplace_back(at_mm.size());
    }
    ScatterGroup& group = groups[g];
    ++group.runs;
    group.packing_seeds.push_back(r.packing_seed);
    group.strength_seeds.push_back(r.strength_seed);
    if (r.bg_percent) bg[g].push_back(*r.bg_percent);
    if (!at_mm.empty()) {
      const RecordedCurve curve = recorded_curve(db, r.id);
      for (std::size_t k = 0; k < at_mm.size(); ++k)
        if (auto f = curve.force_at(units::mm_to_m(at_mm[k]))) forces[g][k].push_back(units::N_to_kN(*f));
    }
  }
  for (std::size_t g = 0; g < groups.size(); ++g) {
    groups[g].bg_percent = spread_of(bg[g]);
    for (const auto& f : forces[g]) groups[g].force_kN.push_back(spread_of(f));
  }
  return groups;
}

namespace {
int reading_only(void*, int action, const char* argument, const char* function, const char*, const char*) {
  switch (action) {
    case SQLITE_SELECT:
    case SQLITE_READ:
    case SQLITE_RECURSIVE:
      return SQLITE_OK;
    case SQLITE_FUNCTION:  // the function's name is the second argument
      return function && sqlite3_stricmp(function, "fts3_tokenizer") == 0 ? SQLITE_DENY : SQLITE_OK;
    default:
      (void)argument;
      return SQLITE_DENY;
  }
}

// The progress handler's deadline: a non-zero return interrupts the statement.
int past_deadline(void* deadline) {
  return std::chrono::steady_clock::now() > *static_cast<std::chrono::steady_clock::time_point*>(deadline) ? 1 : 0;
}
}  // namespace

QueryTable read_only_query(const std::filesystem::path& file, const std::string& sql, const QueryLimits& limits) {
  if (!std::filesystem::exists(file)) throw std::invalid_argument("runs sql: no run database at " + file.string());
  SqliteConnection db(file, SqliteConnection::Mode::read_only);
  {
    Statement probe = db.prepare("SELECT count(*) FROM sqlite_master");  // a non-database shows itself here
    probe.step();
  }
  sqlite3_set_authorizer(db.raw(), reading_only, nullptr);
  auto deadline = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                         std::chrono::duration<double>(limits.timeout_s));
  sqlite3_progress_handler(db.raw(), 10000, past_deadline, &deadline);
  sqlite3_limit(db.raw(), SQLITE_LIMIT_LENGTH, limits.max_value_bytes);
  sqlite3_stmt* raw = nullptr;
  const char* tail = nullptr;
  const std::string refused = "runs sql: refused: only one read-only SELECT is allowed";
  if (sqlite3_prepare_v2(db.raw(), sql.c_str(), -1, &raw, &tail) != SQLITE_OK) {
    const std::string message = sqlite3_errmsg(db.raw());
    if (sqlite3_errcode(db.raw()) == SQLITE_AUTH || message.find("not authorized") != std::string::npos) throw std::invalid_argument(refused + " (" + message + "): " + sql);
    if (sqlite3_errcode(db.raw()) == SQLITE_NOTADB) db.fail("reading it");
    throw std::invalid_argument("runs sql: " + message + ": " + sql);
  }
  std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)> stmt(raw, sqlite3_finalize);
  if (!stmt) throw std::invalid_argument("runs sql: no statement in '" + sql + "'");
  for (const char* c = tail; c && *c; ++c)
    if (!std::isspace(static_cast<unsigned char>(*c)) && *c != ';')
      throw std::invalid_argument(refused + " (a second statement follows: '" + std::string(tail) + "')");
  if (!sqlite3_stmt_readonly(stmt.get())) throw std::invalid_argument(refused + " (this statement writes): " + sql);
  QueryTable table;
  const int columns = sqlite3_column_count(stmt.get());
  for (int c = 0; c < columns; ++c) table.columns.push_back(sqlite3_column_name(stmt.get(), c));
  for (;;) {
    const int rc = sqlite3_step(stmt.get());
    if (rc == SQLITE_DONE) break;
    if (rc == SQLITE_INTERRUPT)
      throw std::invalid_argument("runs sql: stopped after " + number_text(limits.timeout_s) + " s, the time limit (--timeout SECONDS to allow more), with " +
                                  std::to_string(table.rows.size()) + " rows read");
    if (rc == SQLITE_TOOBIG)
      throw std::invalid_argument("runs sql: a value is longer than " + std::to_string(limits.max_value_bytes) + " bytes, the limit of one text or blob");
    if (rc != SQLITE_ROW) throw std::invalid_argument("runs sql: " + std::string(sqlite3_errmsg(db.raw())));
    if (table.rows.size() >= limits.max_rows)
      throw std::invalid_argument("runs sql: more than " + std::to_string(limits.max_rows) +
                                  " rows, the row limit (--limit ROWS to allow more; LIMIT in the query to see the first ones)");
    std::vector<nlohmann::json> row;
    for (int c = 0; c < columns; ++c) {
      switch (sqlite3_column_type(stmt.get(), c)) {
        case SQLITE_INTEGER: row.push_back(sqlite3_column_int64(stmt.get(), c)); break;
        case SQLITE_FLOAT: row.push_back(sqlite3_column_double(stmt.get(), c)); break;
        case SQLITE_NULL: row.push_back(nullptr); break;
        default: {
          const unsigned char* t = sqlite3_column_text(stmt.get(), c);
          row.push_back(std::string(reinterpret_cast<const char*>(t), static_cast<std::size_t>(sqlite3_column_bytes(stmt.get(), c))));
        }
      }
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

}  // namespace ugm
