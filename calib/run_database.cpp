#include "calib/run_database.hpp"

#include "io/packing_store.hpp"

#include <chrono>
#include <random>
#include <thread>

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>

#include "core/build_version.hpp"
#include "io/content_hash.hpp"
#include "io/packing_store.hpp"
#include "core/physics_version.hpp"
#include "core/units.hpp"

namespace ugm {

namespace {

// Forward migrations: entry k takes a database from user_version k to k + 1. Never edit one that
// has shipped; add the next.
const char* const migrations[] = {
    // 0 -> 1: runs and their outputs.
    R"sql(
CREATE TABLE runs (
  id INTEGER PRIMARY KEY,
  simulation_key TEXT NOT NULL,
  experiment_id TEXT NOT NULL,
  experiment_files_sha256 TEXT NOT NULL,
  weakening TEXT NOT NULL,
  fragments TEXT NOT NULL,
  parameters_json TEXT NOT NULL,
  E_GPa REAL NOT NULL, sigma_w_MPa REAL NOT NULL, cw REAL NOT NULL, m REAL NOT NULL,
  mu REAL NOT NULL, mu_wall REAL NOT NULL, nu REAL NOT NULL,
  packing_seed INTEGER NOT NULL,
  strength_seed INTEGER NOT NULL,
  options_json TEXT NOT NULL,
  physics_version TEXT NOT NULL,
  code_version TEXT NOT NULL,
  host TEXT NOT NULL,
  pid INTEGER NOT NULL,
  threads INTEGER NOT NULL,
  status TEXT NOT NULL CHECK (status IN ('running', 'done', 'failed')),
  error TEXT,
  started_at TEXT NOT NULL,
  finished_at TEXT,
  time_step_s REAL, steps INTEGER, wall_s REAL,
  n_particles INTEGER, porosity REAL, bg_percent REAL, n_fractured INTEGER,
  peak_force_kN REAL, compression_at_peak_mm REAL, max_inertial_number REAL,
  peak_force_N REAL, compression_at_peak_m REAL,
  summary_json TEXT
);
CREATE INDEX runs_by_key ON runs (simulation_key, status);
CREATE TABLE run_curve (
  run_id INTEGER NOT NULL REFERENCES runs (id), seq INTEGER NOT NULL,
  compression_m REAL NOT NULL, force_N REAL NOT NULL, time_s REAL NOT NULL, inertial_number REAL NOT NULL,
  head_speed_m_per_s REAL NOT NULL, fractured INTEGER NOT NULL, unloading INTEGER NOT NULL,
  PRIMARY KEY (run_id, seq)) WITHOUT ROWID;
CREATE TABLE run_fractures (
  run_id INTEGER NOT NULL REFERENCES runs (id), seq INTEGER NOT NULL,
  particle INTEGER NOT NULL, time_s REAL NOT NULL, compression_mm REAL NOT NULL,
  x_mm REAL NOT NULL, y_mm REAL NOT NULL, z_mm REAL NOT NULL, diameter_mm REAL NOT NULL,
  contact TEXT NOT NULL, normal_force_N REAL NOT NULL, critical_force_N REAL NOT NULL,
  PRIMARY KEY (run_id, seq)) WITHOUT ROWID;
CREATE TABLE run_sieves (
  run_id INTEGER NOT NULL REFERENCES runs (id), class INTEGER NOT NULL,
  sieve_mm REAL,
  retained_before_percent REAL NOT NULL, retained_after_percent REAL NOT NULL,
  PRIMARY KEY (run_id, class)) WITHOUT ROWID;
)sql",
    // 1 -> 2: studies linked to their runs; finished runs made immutable.
    R"sql(
CREATE TABLE studies (
  id INTEGER PRIMARY KEY,
  kind TEXT NOT NULL CHECK (kind IN ('calibration', 'validation', 'scatter')),
  experiment_id TEXT NOT NULL,
  arguments_json TEXT NOT NULL,
  code_version TEXT NOT NULL,
  status TEXT NOT NULL CHECK (status IN ('running', 'done', 'failed')),
  started_at TEXT NOT NULL,
  finished_at TEXT,
  result_json TEXT
);
CREATE TABLE study_runs (
  study_id INTEGER NOT NULL REFERENCES studies (id),
  run_id INTEGER NOT NULL REFERENCES runs (id),
  role TEXT NOT NULL,
  PRIMARY KEY (study_id, run_id, role)) WITHOUT ROWID;
CREATE INDEX runs_by_experiment ON runs (experiment_id, status);
CREATE TRIGGER runs_finished_are_final BEFORE UPDATE ON runs WHEN OLD.status != 'running'
  BEGIN SELECT RAISE(ABORT, 'a finished run is never changed'); END;
CREATE TRIGGER runs_are_never_deleted BEFORE DELETE ON runs
  BEGIN SELECT RAISE(ABORT, 'runs are never deleted'); END;
)sql",
    // 2 -> 3: how many curve and fracture rows a finished run has, so a reused run whose rows were
    // lost is refused rather than returned short. Runs finished before this stay NULL (unchecked).
    R"sql(
ALTER TABLE runs ADD COLUMN curve_points INTEGER;
ALTER TABLE runs ADD COLUMN fracture_points INTEGER;
)sql",
    // 3 -> 4: diagnosis studies (issue 16). SQLite cannot change a CHECK in place: the table is
    // copied into one that allows the new kind, its ids kept, so study_runs still points at them.
    R"sql(
CREATE TABLE studies_v4 (
  id INTEGER PRIMARY KEY,
  kind TEXT NOT NULL CHECK (kind IN ('calibration', 'validation', 'scatter', 'diagnosis')),
  experiment_id TEXT NOT NULL,
  arguments_json TEXT NOT NULL,
  code_version TEXT NOT NULL,
  status TEXT NOT NULL CHECK (status IN ('running', 'done', 'failed')),
  started_at TEXT NOT NULL,
  finished_at TEXT,
  result_json TEXT
);
INSERT INTO studies_v4 SELECT id, kind, experiment_id, arguments_json, code_version, status, started_at, finished_at, result_json FROM studies;
DROP TABLE studies;
ALTER TABLE studies_v4 RENAME TO studies;
)sql"};
static_assert(sizeof(migrations) / sizeof(migrations[0]) == run_database_schema_version);

// The base model's parameters, which schema 1 gave columns of their own (the migration above
// spells them because it is frozen; what is inserted comes from the parameter table).
std::vector<std::string> base_parameter_columns() {
  std::vector<std::string> names;
  for (const ParameterDeclaration& d : ModelParameters().declarations()) names.push_back(d.name);
  return names;
}

constexpr const char* now_sql = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";

int read_user_version(SqliteConnection& db) {
  Statement s = db.prepare("PRAGMA user_version");
  s.step();
  return static_cast<int>(s.integer(0));
}

void migrate(SqliteConnection& db, int target) {
  for (;;) {
    Transaction t(db);  // BEGIN IMMEDIATE: two processes opening a new file migrate one after the other
    const int version = read_user_version(db);
    if (version >= target) return;
    db.execute(migrations[version]);
    db.execute("PRAGMA user_version = " + std::to_string(version + 1));
    t.commit();
  }
}

bool access_allows_writing(const std::filesystem::path& file) { return ::access(file.c_str(), W_OK) == 0; }

// Switching a new file to WAL needs an exclusive lock, and SQLite does not call the busy handler
// for it: two processes creating one database at once had one fail with "database is locked".
// Retry with a short randomised sleep, up to the same minute the busy timeout gives a writer.
void switch_to_wal(SqliteConnection& db) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::minstd_rand jitter(static_cast<unsigned>(getpid()));
  for (;;) {
    const int rc = sqlite3_exec(db.raw(), "PRAGMA journal_mode = WAL", nullptr, nullptr, nullptr);
    if (rc == SQLITE_OK) return;
    const int code = rc & 0xff;
    if ((code != SQLITE_BUSY && code != SQLITE_LOCKED) || std::chrono::steady_clock::now() > give_up) db.fail("switching to WAL");
    std::this_thread::sleep_for(std::chrono::milliseconds(5 + jitter() % 20));
  }
}

void open_checked(SqliteConnection& db, const std::filesystem::path& file) {
  // The first statement that reads the file is where a non-database shows itself.
  Statement probe = db.prepare("SELECT count(*) FROM sqlite_master");
  probe.step();
  // Flipped bytes inside pages read as if fine; quick_check (pages and their structure, not the
  // index contents) finds them in milliseconds for a database of thousands of runs.
  Statement check = db.prepare("PRAGMA quick_check(1)");
  if (check.step() && check.text(0) != "ok")
    throw SqliteError("run database " + file.string() + ": the file is damaged (quick_check: " + check.text(0).substr(0, 200) +
                      "); restore it from a copy, or give another --db path");
  const int version = read_user_version(db);
  if (version > run_database_schema_version)
    throw SqliteError("run database " + file.string() + ": schema version " + std::to_string(version) +
                      " is newer than this ugmcalib understands (" + std::to_string(run_database_schema_version) +
                      "); use a newer ugmcalib, or give another --db path");
}

}  // namespace

std::filesystem::path default_run_database_path(const std::string& given) {
  if (!given.empty()) return given;
  if (const char* env = std::getenv("UGMCALIB_DB"); env && *env) return env;
  return "ugmcalib-runs.sqlite";
}

std::string this_host() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

std::string effective_status(const std::string& status, const std::string& host, std::int64_t pid) {
  if (status != "running") return status;
  if (host != this_host()) return "running";  // cannot tell from here
  const bool alive = kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
  return alive ? "running" : "interrupted";
}

RunDatabase::RunDatabase(const std::filesystem::path& file, Access access)
    : file_(file),
      db_(file, access == Access::read_only ? SqliteConnection::Mode::read_only : SqliteConnection::Mode::read_write_create) {
  // SQLite opens a file it cannot write read-only without a word; a command that records says so.
  if (access == Access::read_write && (sqlite3_db_readonly(db_.raw(), "main") == 1 ||
                                       (std::filesystem::exists(file_) && !access_allows_writing(file_))))
    throw SqliteError("run database " + file_.string() + ": the file is read-only, and this command records runs in it; "
                      "give a writable --db (a copy of the file keeps every run it holds)");
  open_checked(db_, file_);
  if (access == Access::read_only) {
    const int version = read_user_version(db_);
    if (version < run_database_schema_version && access_allows_writing(file_)) {
      // An older file the user can write is migrated once (forward only, nothing lost), then read.
      RunDatabase migrated(file_, Access::read_write);
    } else if (version < run_database_schema_version)
      throw SqliteError("run database " + file_.string() + ": schema version " + std::to_string(version) + " is older than this ugmcalib's (" +
                        std::to_string(run_database_schema_version) + "); a command that records runs (simulate) migrates it, or copy it somewhere writable");
    return;
  }
  switch_to_wal(db_);
  // Migrations run before foreign keys are enforced: one that rebuilds a parent table (3 -> 4)
  // drops it while its children still point at it (SQLite's documented way to change a schema).
  migrate(db_, run_database_schema_version);
  db_.execute("PRAGMA foreign_keys = ON");
}

void RunDatabase::create_at_version(const std::filesystem::path& file, int version) {
  SqliteConnection db(file, SqliteConnection::Mode::read_write_create);
  migrate(db, version);
}

int RunDatabase::schema_version_of(const std::filesystem::path& file) {
  SqliteConnection db(file, SqliteConnection::Mode::read_only);
  return read_user_version(db);
}

std::optional<std::int64_t> RunDatabase::find_done(const std::string& key) {
  Statement s = db_.prepare("SELECT id FROM runs WHERE simulation_key = ?1 AND status = 'done' ORDER BY id LIMIT 1");
  s.bind(1, key);
  if (s.step()) return s.integer(0);
  return std::nullopt;
}

std::int64_t RunDatabase::begin_run(const Experiment& e, const ModelParameters& p, const RunOptions& o, const std::string& key,
                                    int threads, const std::optional<RunProcess>& process) {
  const RunProcess where = process ? *process : RunProcess{this_host(), static_cast<std::int64_t>(getpid())};
  std::vector<std::filesystem::path> files{e.definition_file};
  for (const auto& r : e.repetitions)
    if (!r.curve_file.empty()) files.push_back(r.curve_file);
  nlohmann::ordered_json options = {
      {"speed_mm_per_s", o.speed_mm_per_s ? nlohmann::ordered_json(*o.speed_mm_per_s) : nlohmann::ordered_json(nullptr)},
      {"time_step_safety", o.time_step_safety},
      {"record_every_mm", o.record_every_mm},
      {"specimen_mass_g", e.mass_g},
      {"preparation", preparation_json(o.preparation)}};
  if (!o.default_speed_control()) options["target_inertial_number"] = o.target_inertial_number;  // recorded where it differs, as in the key
  // The table's columns of the base model's parameters (schema 1), named from the parameter table;
  // every parameter, a variant's included, is in parameters_json.
  const std::vector<std::string> columns = base_parameter_columns();
  std::string names, slots;
  for (std::size_t k = 0; k < columns.size(); ++k) {
    names += columns[k] + ", ";
    slots += "?" + std::to_string(7 + k) + ", ";
  }
  const int next = 7 + static_cast<int>(columns.size());
  std::string sql = "INSERT INTO runs (simulation_key, experiment_id, experiment_files_sha256, weakening, fragments, parameters_json, " + names +
                    "packing_seed, strength_seed, options_json, physics_version, code_version, host, pid, threads, status, started_at) "
                    "VALUES (?1, ?2, ?3, ?4, ?5, ?6, " + slots;
  for (int k = 0; k < 8; ++k) sql += "?" + std::to_string(next + k) + ", ";
  Statement s = db_.prepare(sql + "'running', " + now_sql + ")");
  s.bind(1, key).bind(2, e.id).bind(3, sha256_of_files(files)).bind(4, p.weakening).bind(5, p.fragments).bind(6, parameters_json(p).dump());
  for (std::size_t k = 0; k < columns.size(); ++k) s.bind(7 + static_cast<int>(k), p.value(columns[k]));
  s.bind(next, static_cast<std::int64_t>(o.packing_seed)).bind(next + 1, static_cast<std::int64_t>(o.strength_seed));
  s.bind(next + 2, options.dump()).bind(next + 3, std::string(physics_version)).bind(next + 4, std::string(build_version()));
  s.bind(next + 5, where.host).bind(next + 6, where.pid).bind(next + 7, static_cast<std::int64_t>(threads));
  s.run();
  return db_.last_insert_id();
}

void RunDatabase::finish_run(std::int64_t id, const RunResult& r) {
  Transaction t(db_);
  Statement curve = db_.prepare(
      "INSERT INTO run_curve (run_id, seq, compression_m, force_N, time_s, inertial_number, head_speed_m_per_s, fractured, "
      "unloading) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
  for (std::size_t k = 0; k < r.compression.curve.size(); ++k) {
    const CurvePoint& p = r.compression.curve[k];
    curve.bind(1, id).bind(2, static_cast<std::int64_t>(k)).bind(3, p.compression_m).bind(4, p.force_N);
    curve.bind(5, p.time_s).bind(6, p.inertial_number).bind(7, p.head_speed_m_per_s);
    curve.bind(8, static_cast<std::int64_t>(p.fractured)).bind(9, static_cast<std::int64_t>(p.unloading));
    curve.run();
    curve.reset();
  }
  Statement fracture = db_.prepare(
      "INSERT INTO run_fractures (run_id, seq, particle, time_s, compression_mm, x_mm, y_mm, z_mm, diameter_mm, contact, "
      "normal_force_N, critical_force_N) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)");
  for (std::size_t k = 0; k < r.fractures.size(); ++k) {
    const FractureRecord& f = r.fractures[k];
    fracture.bind(1, id).bind(2, static_cast<std::int64_t>(k)).bind(3, static_cast<std::int64_t>(f.particle)).bind(4, f.time_s);
    fracture.bind(5, f.compression_mm).bind(6, f.x_mm).bind(7, f.y_mm).bind(8, f.z_mm).bind(9, f.diameter_mm).bind(10, f.contact);
    fracture.bind(11, f.normal_force_N).bind(12, f.critical_force_N);
    fracture.run();
    fracture.reset();
  }
  Statement sieve = db_.prepare(
      "INSERT INTO run_sieves (run_id, class, sieve_mm, retained_before_percent, retained_after_percent) VALUES (?1, ?2, ?3, ?4, ?5)");
  for (std::size_t k = 0; k < r.retained_before_percent.size(); ++k) {
    sieve.bind(1, id).bind(2, static_cast<std::int64_t>(k));
    if (k == 0) sieve.bind(3, std::nullopt);
    else sieve.bind(3, r.sieves_mm[k - 1]);
    sieve.bind(4, r.retained_before_percent[k]).bind(5, r.retained_after_percent[k]);
    sieve.run();
    sieve.reset();
  }
  Statement done = db_.prepare(std::string(
      "UPDATE runs SET status = 'done', finished_at = ") + now_sql +
      ", time_step_s = ?2, steps = ?3, wall_s = ?4, n_particles = ?5, porosity = ?6, bg_percent = ?7, n_fractured = ?8, "
      "peak_force_kN = ?9, compression_at_peak_mm = ?10, max_inertial_number = ?11, summary_json = ?12, "
      "peak_force_N = ?13, compression_at_peak_m = ?14, curve_points = ?15, fracture_points = ?16 "
      "WHERE id = ?1 AND status = 'running'");
  done.bind(1, id).bind(2, r.compression.time_step_s).bind(3, static_cast<std::int64_t>(r.compression.steps)).bind(4, r.wall_s);
  done.bind(5, static_cast<std::int64_t>(r.n_particles)).bind(6, r.porosity).bind(7, r.bg_percent);
  done.bind(8, static_cast<std::int64_t>(r.n_fractured)).bind(9, units::N_to_kN(r.compression.peak_force_N));
  done.bind(10, units::m_to_mm(r.compression.compression_at_peak_m)).bind(11, r.compression.max_inertial_number);
  done.bind(12, r.summary_json().dump()).bind(13, r.compression.peak_force_N).bind(14, r.compression.compression_at_peak_m);
  done.bind(15, static_cast<std::int64_t>(r.compression.curve.size())).bind(16, static_cast<std::int64_t>(r.fractures.size()));
  done.run();
  if (sqlite3_changes(db_.raw()) != 1)
    throw SqliteError("run database " + file_.string() + ": run " + std::to_string(id) + " is no longer 'running'; its outputs were not recorded");
  t.commit();
}

void RunDatabase::fail_run(std::int64_t id, const std::string& error) {
  Statement s = db_.prepare(std::string("UPDATE runs SET status = 'failed', error = ?2, finished_at = ") + now_sql +
                            " WHERE id = ?1 AND status = 'running'");
  s.bind(1, id).bind(2, error);
  s.run();
}

RunResult RunDatabase::load_result(std::int64_t id) {
  Statement row = db_.prepare("SELECT status, summary_json, experiment_id, parameters_json, packing_seed, strength_seed, options_json, "
                              "threads, peak_force_N, compression_at_peak_m, curve_points, fracture_points FROM runs WHERE id = ?1");
  row.bind(1, id);
  if (!row.step()) throw SqliteError("run database " + file_.string() + ": no run " + std::to_string(id));
  if (row.text(0) != "done") throw SqliteError("run database " + file_.string() + ": run " + std::to_string(id) + " is " + row.text(0) + ", not done");
  const nlohmann::json s = nlohmann::json::parse(row.text(1));
  const nlohmann::json options = nlohmann::json::parse(row.text(6));
  RunResult r;
  r.experiment_id = row.text(2);
  r.parameters = parameters_from_json(nlohmann::json::parse(row.text(3)), "run " + std::to_string(id) + " parameters");
  r.options.packing_seed = static_cast<std::uint64_t>(row.integer(4));
  r.options.strength_seed = static_cast<std::uint64_t>(row.integer(5));
  if (options["speed_mm_per_s"].is_number()) r.options.speed_mm_per_s = options["speed_mm_per_s"].get<double>();
  r.options.time_step_safety = options["time_step_safety"].get<double>();
  r.options.record_every_mm = options["record_every_mm"].get<double>();
  r.options.target_inertial_number = options.value("target_inertial_number", default_target_inertial_number);
  // Runs recorded before the preparation was were made from packing-v2's single pour.
  r.options.preparation = options.contains("preparation")
                              ? preparation_from_json(options["preparation"], "run " + std::to_string(id) + " options_json.preparation")
                              : PreparationSpec::legacy();
  r.threads = static_cast<int>(row.integer(7));
  r.n_particles = s["n_particles"].get<std::size_t>();
  r.porosity = s["porosity"].get<double>();
  r.porosity_at_preload = s.value("porosity_at_preload", static_cast<double>(NAN));  // not recorded before issue 14
  r.compression.head_contacts_at_preload = s.value("head_contacts_at_preload", -1);
  r.deposition_friction = s["deposition_friction"].get<double>();
  r.packing_from_cache = s["packing_from_cache"].get<bool>();
  r.packing_wall_s = s["packing_wall_s"].get<double>();
  r.bg_percent = s["bg_percent"].get<double>();
  r.n_fractured = s["n_fractured"].get<std::size_t>();
  r.wall_s = s["wall_s"].get<double>();
  r.particle_steps_per_s = s["particle_steps_per_s"].get<double>();
  const std::optional<std::int64_t> curve_points = row.is_null(10) ? std::nullopt : std::optional<std::int64_t>(row.integer(10));
  const std::optional<std::int64_t> fracture_points = row.is_null(11) ? std::nullopt : std::optional<std::int64_t>(row.integer(11));
  r.compression.peak_force_N = row.real(8);  // SI columns: a reused run is bit-identical to the simulated one
  r.compression.compression_at_peak_m = row.real(9);
  r.compression.max_inertial_number = s["max_inertial_number"].get<double>();
  r.compression.steps = s["steps"].get<std::uint64_t>();
  r.compression.time_step_s = s["time_step_s"].get<double>();
  r.compression.time_step_safety = s["time_step_safety_factor"].get<double>();
  r.compression.critical_time_step_s = s["critical_time_step_s"].get<double>();
  r.sieves_mm = s["sieves_mm"].get<std::vector<double>>();
  r.retained_before_percent = s["retained_before_percent"].get<std::vector<double>>();
  r.retained_after_percent = s["retained_after_percent"].get<std::vector<double>>();

  Statement curve = db_.prepare("SELECT compression_m, force_N, time_s, inertial_number, head_speed_m_per_s, fractured, unloading "
                                "FROM run_curve WHERE run_id = ?1 ORDER BY seq");
  curve.bind(1, id);
  while (curve.step())
    r.compression.curve.push_back({curve.real(0), curve.real(1), curve.real(2), curve.real(3), curve.real(4),
                                   static_cast<int>(curve.integer(5)), curve.integer(6) != 0});
  Statement fractures = db_.prepare("SELECT particle, time_s, compression_mm, x_mm, y_mm, z_mm, diameter_mm, contact, normal_force_N, "
                                    "critical_force_N FROM run_fractures WHERE run_id = ?1 ORDER BY seq");
  fractures.bind(1, id);
  while (fractures.step())
    r.fractures.push_back({static_cast<std::uint32_t>(fractures.integer(0)), fractures.real(1), fractures.real(2), fractures.real(3),
                           fractures.real(4), fractures.real(5), fractures.real(6), fractures.text(7), fractures.real(8), fractures.real(9)});
  // A reused run must be the run that was recorded: rows lost to damage make it an error, never a
  // shorter result.
  const auto check_count = [&](const std::optional<std::int64_t>& recorded, std::size_t found, const char* what) {
    if (recorded && *recorded != static_cast<std::int64_t>(found))
      throw SqliteError("run database " + file_.string() + ": run " + std::to_string(id) + " recorded " + std::to_string(*recorded) + " " +
                        what + " rows but " + std::to_string(found) + " are there; the file is damaged (restore it from a copy)");
  };
  check_count(curve_points, r.compression.curve.size(), "curve");
  check_count(fracture_points, r.fractures.size(), "fracture");
  return r;
}

std::vector<std::string> RunDatabase::simulation_keys(const std::vector<std::int64_t>& run_ids) {
  Statement s = db_.prepare("SELECT simulation_key FROM runs WHERE id = ?1");
  std::vector<std::string> keys;
  for (std::int64_t id : run_ids) {
    s.bind(1, id);
    if (!s.step()) throw SqliteError("run database " + file_.string() + ": no run " + std::to_string(id));
    keys.push_back(s.text(0));
    s.reset();
  }
  return keys;
}

std::int64_t RunDatabase::begin_study(const std::string& kind, const std::string& experiment_id, const nlohmann::json& arguments) {
  Statement s = db_.prepare(std::string("INSERT INTO studies (kind, experiment_id, arguments_json, code_version, status, started_at) "
                                        "VALUES (?1, ?2, ?3, ?4, 'running', ") + now_sql + ")");
  s.bind(1, kind).bind(2, experiment_id).bind(3, arguments.dump()).bind(4, std::string(build_version()));
  s.run();
  return db_.last_insert_id();
}

void RunDatabase::link_study_run(std::int64_t study_id, std::int64_t run_id, const std::string& role) {
  Statement s = db_.prepare("INSERT OR IGNORE INTO study_runs (study_id, run_id, role) VALUES (?1, ?2, ?3)");
  s.bind(1, study_id).bind(2, run_id).bind(3, role);
  s.run();
}

void RunDatabase::finish_study(std::int64_t study_id, const std::string& status, const nlohmann::json& result) {
  Statement s = db_.prepare(std::string("UPDATE studies SET status = ?2, result_json = ?3, finished_at = ") + now_sql + " WHERE id = ?1");
  s.bind(1, study_id).bind(2, status).bind(3, result.dump());
  s.run();
}

}  // namespace ugm
