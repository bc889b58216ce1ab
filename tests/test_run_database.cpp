// The run database: schema migration and refusal, immutability of finished runs, reuse that is
// bit-identical to simulating, filters that bind values, read-only SQL.

#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <vector>

#include <filesystem>
#include <fstream>

#include "calib/recorded_simulation.hpp"
#include "calib/run_queries.hpp"

#include "tests/test_paths.hpp"

namespace fs = std::filesystem;

namespace {

using ugm::test::fixtures;

fs::path db_scratch(const std::string& name) { return ugm::test::scratch("db_" + name); }

ugm::RunOptions mini_options(const fs::path& dir) {
  ugm::RunOptions o;
  o.cache_dir = dir / "cache";
  return o;
}

}  // namespace

TEST_CASE("a schema-3 database takes diagnosis studies, with its studies and their links kept", "[db][diagnosis]") {
  const fs::path dir = db_scratch("migrate_v4");
  const fs::path file = dir / "v3.sqlite";
  ugm::RunDatabase::create_at_version(file, 3);
  {
    ugm::SqliteConnection old(file, ugm::SqliteConnection::Mode::read_write_create);
    old.execute("INSERT INTO runs (simulation_key, experiment_id, experiment_files_sha256, weakening, fragments, parameters_json, "
                "E_GPa, sigma_w_MPa, cw, m, mu, mu_wall, nu, packing_seed, strength_seed, options_json, physics_version, "
                "code_version, host, pid, threads, status, started_at) VALUES ('k', 'mini_equal', 'h', 'stiffness-reduction', "
                "'next-smaller-sieve', '{}', 45, 300, 0.3, 3.87, 0.7, 0.7, 0.15, 1, 1, '{}', 'p', 'c', 'host', 1, 1, 'done', "
                "'2026-01-01T00:00:00Z')");
    old.execute("INSERT INTO studies (id, kind, experiment_id, arguments_json, code_version, status, started_at) VALUES "
                "(7, 'calibration', 'mini_equal', '{}', 'c', 'done', '2026-01-01T00:00:00Z')");
    old.execute("INSERT INTO study_runs (study_id, run_id, role) VALUES (7, 1, 'optimum')");
    CHECK_THROWS(old.execute("INSERT INTO studies (kind, experiment_id, arguments_json, code_version, status, started_at) VALUES "
                             "('diagnosis', 'x', '{}', 'c', 'done', 'now')"));
  }
  ugm::RunDatabase db(file);
  CHECK(ugm::RunDatabase::schema_version_of(file) == ugm::run_database_schema_version);
  ugm::Statement s = db.connection().prepare("SELECT s.kind, r.role FROM studies s JOIN study_runs r ON r.study_id = s.id WHERE s.id = 7");
  REQUIRE(s.step());
  CHECK(s.text(0) == "calibration");
  CHECK(s.text(1) == "optimum");
  const std::int64_t study = db.begin_study("diagnosis", "mini_equal", {{"seeds", 1}});
  CHECK(study > 7);
  db.link_study_run(study, 1, "diagnosis");
  CHECK_THROWS(db.link_study_run(study, 999, "diagnosis"));  // the foreign keys hold again after the rebuild
  CHECK_THROWS(db.begin_study("astrology", "mini_equal", {}));
}

TEST_CASE("an older database is migrated with its runs intact", "[db]") {
  const fs::path dir = db_scratch("migrate");
  const fs::path file = dir / "old.sqlite";
  ugm::RunDatabase::create_at_version(file, 1);
  REQUIRE(ugm::RunDatabase::schema_version_of(file) == 1);
  const ugm::Experiment mini = ugm::load_experiment((fixtures / "mini_equal").string());
  {
    // A version-1 database holds runs but no studies yet; write one run the way version 1 did.
    ugm::SqliteConnection old(file, ugm::SqliteConnection::Mode::read_write_create);
    old.execute("INSERT INTO runs (simulation_key, experiment_id, experiment_files_sha256, weakening, fragments, parameters_json, "
                "E_GPa, sigma_w_MPa, cw, m, mu, mu_wall, nu, packing_seed, strength_seed, options_json, physics_version, "
                "code_version, host, pid, threads, status, started_at, bg_percent) VALUES ('k', 'mini_equal', 'h', "
                "'stiffness-reduction', 'next-smaller-sieve', '{}', 45, 300, 0.3, 3.87, 0.7, 0.7, 0.15, 1, 1, '{}', 'p', 'c', "
                "'host', 1, 1, 'done', '2026-01-01T00:00:00Z', 2.5)");
  }
  ugm::RunDatabase db(file);
  CHECK(ugm::RunDatabase::schema_version_of(file) == ugm::run_database_schema_version);
  ugm::Statement s = db.connection().prepare("SELECT bg_percent FROM runs WHERE simulation_key = 'k'");
  REQUIRE(s.step());
  CHECK(s.real(0) == 2.5);
  // what version 2 added is there and works
  const std::int64_t study = db.begin_study("calibration", "mini_equal", {{"seeds", 1}});
  db.link_study_run(study, 1, "evaluation");
  CHECK_THROWS_WITH(db.connection().execute("UPDATE runs SET bg_percent = 3 WHERE id = 1"), Catch::Contains("a finished run is never changed"));
  CHECK_THROWS_WITH(db.connection().execute("DELETE FROM runs"), Catch::Contains("runs are never deleted"));
}

TEST_CASE("a newer database and a file that is not a database are refused clearly", "[db]") {
  const fs::path dir = db_scratch("refuse");
  const fs::path newer = dir / "newer.sqlite";
  { ugm::RunDatabase db(newer); }
  { ugm::SqliteConnection c(newer, ugm::SqliteConnection::Mode::read_write_create); c.execute("PRAGMA user_version = 99"); }
  CHECK_THROWS_WITH(ugm::RunDatabase(newer), Catch::Contains("newer.sqlite") && Catch::Contains("schema version 99 is newer"));
  const fs::path text = dir / "notes.txt";
  std::ofstream(text) << "these are my lab notes, not a database\n";
  CHECK_THROWS_WITH(ugm::RunDatabase(text), Catch::Contains("notes.txt") && Catch::Contains("not an SQLite database"));
  CHECK_THROWS_WITH(ugm::read_only_query(text, "SELECT 1"), Catch::Contains("notes.txt") && Catch::Contains("not an SQLite database"));
}

TEST_CASE("a reused run is bit-identical to the simulated one", "[db][simulation]") {
  const fs::path dir = db_scratch("reuse");
  ugm::RunDatabase db(dir / "runs.sqlite");
  const ugm::Experiment mini = ugm::load_experiment((fixtures / "mini_equal").string());
  const ugm::ModelParameters p;
  const ugm::RecordedRun first = ugm::simulate_recorded(db, mini, p, mini_options(dir));
  const ugm::RecordedRun second = ugm::simulate_recorded(db, mini, p, mini_options(dir));
  CHECK_FALSE(first.reused);
  CHECK(second.reused);
  CHECK(second.run_id == first.run_id);
  CHECK(second.result.bg_percent == first.result.bg_percent);
  CHECK(second.result.compression.peak_force_N == first.result.compression.peak_force_N);
  REQUIRE(second.result.compression.curve.size() == first.result.compression.curve.size());
  for (std::size_t k = 0; k < first.result.compression.curve.size(); ++k) {
    CHECK(second.result.compression.curve[k].compression_m == first.result.compression.curve[k].compression_m);
    CHECK(second.result.compression.curve[k].force_N == first.result.compression.curve[k].force_N);
  }
  CHECK(second.result.fractures.size() == first.result.fractures.size());
  CHECK(second.result.retained_after_percent == first.result.retained_after_percent);
  // A different seed or parameter is a different run.
  ugm::RunOptions other_seed = mini_options(dir);
  other_seed.strength_seed = 2;
  CHECK_FALSE(ugm::simulate_recorded(db, mini, p, other_seed).reused);
  // Thread count is not part of a run's identity (results are bit-identical for any count).
  ugm::RunOptions two_threads = mini_options(dir);
  two_threads.threads = 2;
  CHECK(ugm::simulate_recorded(db, mini, p, two_threads).reused);
  // Another target of the head speed control is another run, and is read back with its target.
  ugm::RunOptions slower = mini_options(dir);
  slower.target_inertial_number = 3e-4;
  const ugm::RecordedRun controlled = ugm::simulate_recorded(db, mini, p, slower);
  CHECK_FALSE(controlled.reused);
  CHECK(db.load_result(controlled.run_id).options.target_inertial_number == 3e-4);
  CHECK(db.load_result(first.run_id).options.target_inertial_number == ugm::default_target_inertial_number);
  CHECK(ugm::simulate_recorded(db, mini, p, slower).reused);
}

TEST_CASE("filters reach SQL only as bound values", "[db]") {
  const fs::path dir = db_scratch("filters");
  ugm::RunDatabase db(dir / "runs.sqlite");
  const ugm::Experiment mini = ugm::load_experiment((fixtures / "mini_equal").string());
  ugm::ModelParameters p;
  ugm::simulate_recorded(db, mini, p, mini_options(dir));
  p.set("cw", 0.5);
  ugm::simulate_recorded(db, mini, p, mini_options(dir));

  ugm::RunFilter hostile;
  hostile.experiment = "x' OR '1'='1";
  CHECK(ugm::list_runs(db, hostile).empty());
  hostile.experiment = "mini_equal'; DROP TABLE runs; --";
  CHECK(ugm::list_runs(db, hostile).empty());
  CHECK(ugm::list_runs(db, {}).size() == 2);  // the table is still there

  ugm::RunFilter by_cw;
  by_cw.parameters.push_back(ugm::parse_parameter_range("cw=0.3"));
  REQUIRE(ugm::list_runs(db, by_cw).size() == 1);
  CHECK(ugm::list_runs(db, by_cw)[0].parameters["cw"] == 0.3);
  by_cw.parameters = {ugm::parse_parameter_range("cw=0.2:0.6")};
  CHECK(ugm::list_runs(db, by_cw).size() == 2);
  CHECK_THROWS_WITH(ugm::parse_parameter_range("cw) OR (1=1"), Catch::Contains("unknown parameter"));
  CHECK_THROWS_WITH(ugm::parse_parameter_range("cw=0.3 OR 1"), Catch::Contains("is not a number"));
  CHECK_THROWS_WITH(ugm::parse_parameter_range("id=1"), Catch::Contains("unknown parameter 'id'"));

  const auto groups = ugm::scatter_runs(db, {}, {0.5});
  REQUIRE(groups.size() == 2);
  CHECK(groups[0].runs == 1);
  CHECK(groups[0].force_kN[0].count == 1);
}

TEST_CASE("runs sql refuses anything but one read-only SELECT", "[db]") {
  const fs::path dir = db_scratch("sql");
  const fs::path file = dir / "runs.sqlite";
  { ugm::RunDatabase db(file); }
  for (const std::string bad : {"DELETE FROM runs", "UPDATE runs SET cw = 1", "DROP TABLE runs", "ATTACH 'other.db' AS other",
                                "SELECT 1; DELETE FROM runs", "INSERT INTO studies (kind) VALUES ('x')", "PRAGMA user_version = 7",
                                "CREATE TABLE t (x)"})
    CHECK_THROWS_WITH(ugm::read_only_query(file, bad), Catch::Contains("refused") || Catch::Contains("readonly") || Catch::Contains("read-only"));
  CHECK_FALSE(fs::exists(dir / "other.db"));
  const ugm::QueryTable t = ugm::read_only_query(file, "SELECT count(*) AS n FROM runs");
  REQUIRE(t.rows.size() == 1);
  CHECK(t.columns[0] == "n");
  CHECK(t.rows[0][0] == 0);
  CHECK(ugm::RunDatabase::schema_version_of(file) == ugm::run_database_schema_version);
}

TEST_CASE("processes that create one database at the same moment all open it", "[db]") {
  // Four processes released at one instant open a file that does not exist yet, 20 times. The
  // switch of a new file to WAL takes an exclusive lock outside SQLite's busy handler, and failed
  // one of two `simulate`s with "database is locked" in 3 of 17 pairs before it was retried.
  const fs::path dir = db_scratch("first_use");
  constexpr int rounds = 20, processes = 4;
  int failures = 0;
  for (int round = 0; round < rounds; ++round) {
    const fs::path file = dir / ("race" + std::to_string(round) + ".sqlite");
    const auto start = std::chrono::steady_clock::now() + std::chrono::milliseconds(50);
    std::vector<pid_t> children;
    for (int p = 0; p < processes; ++p) {
      const pid_t child = fork();
      if (child == 0) {
        while (std::chrono::steady_clock::now() < start) {
        }
        try {
          ugm::RunDatabase db(file);
          _exit(0);
        } catch (...) {
          _exit(1);
        }
      }
      children.push_back(child);
    }
    for (pid_t child : children) {
      int status = 0;
      waitpid(child, &status, 0);
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) ++failures;
    }
  }
  CHECK(failures == 0);
}
