// `ugmcalib runs list | show | scatter | export | sql`: questions asked of the run database.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/commands.hpp"
#include "core/model_registry.hpp"
#include "apps/model_options.hpp"
#include "calib/run_queries.hpp"
#include "core/units.hpp"

namespace ugm::apps {

namespace {

struct FilterOptions {
  std::string db;
  std::string experiment, status, since, until;
  std::int64_t packing_seed = -1, strength_seed = -1, limit = 50;
  std::vector<std::string> parameters;

  RunFilter filter() const {
    RunFilter f;
    if (!experiment.empty()) f.experiment = experiment;
    if (!status.empty()) f.status = status;
    if (!since.empty()) f.since = since;
    if (!until.empty()) f.until = until;
    if (packing_seed >= 0) f.packing_seed = packing_seed;
    if (strength_seed >= 0) f.strength_seed = strength_seed;
    for (const auto& p : parameters) f.parameters.push_back(parse_parameter_range(p));
    f.limit = limit;
    return f;
  }
};

void add_filter_options(CLI::App& cmd, FilterOptions& o) {
  cmd.add_option("--experiment", o.experiment, "only runs of this experiment id");
  cmd.add_option("--status", o.status, "running, done, failed or interrupted");
  cmd.add_option("--packing-seed", o.packing_seed, "only this packing seed");
  cmd.add_option("--strength-seed", o.strength_seed, "only this strength seed");
  cmd.add_option("--param", o.parameters, "parameter range NAME=MIN:MAX or NAME=VALUE (" + builtin_model_registry().parameter_names_text() + "); repeatable");
  cmd.add_option("--since", o.since, "started at or after this UTC date/time (e.g. 2026-12-14)");
  cmd.add_option("--until", o.until, "started before this UTC date/time");
  cmd.add_option("--limit", o.limit, "most rows, newest first (0: all)")->capture_default_str();
}

void add_db_option(CLI::App& cmd, std::string& db) {
  cmd.add_option("--db", db, "run database (default: $UGMCALIB_DB, else ugmcalib-runs.sqlite here)");
}

std::filesystem::path existing_db(const std::string& given) {
  const std::filesystem::path file = default_run_database_path(given);
  if (!std::filesystem::exists(file)) throw std::invalid_argument("no run database at " + file.string() + " (give --db PATH or set UGMCALIB_DB)");
  return file;
}

std::string number_or_dash(const std::optional<double>& v, const char* format) {
  if (!v) return "-";
  char text[32];
  std::snprintf(text, sizeof text, format, *v);
  return text;
}

// The base model's parameters, in key order: the columns of the listing and the CSV (a variant's
// own parameters are in the JSON listing).
std::vector<ParameterDeclaration> listed_parameters() { return ModelParameters().declarations(); }

double recorded(const nlohmann::json& parameters, const ParameterDeclaration& d) {
  return parameters.contains(d.name) ? parameters[d.name].get<double>() : d.default_value;
}

void print_rows(const std::vector<RunRow>& rows) {
  const std::vector<ParameterDeclaration> listed = listed_parameters();
  std::printf("%6s %-14s %-11s %-20s", "id", "experiment", "status", "started (UTC)");
  for (const auto& d : listed) std::printf(" %8s", d.symbol.substr(0, 8).c_str());
  std::printf(" %6s %6s %8s %8s %9s %8s\n", "pseed", "sseed", "Bg %", "peak kN", "u@peak mm", "wall s");
  for (const RunRow& r : rows) {
    std::printf("%6lld %-14s %-11s %-20s", static_cast<long long>(r.id), r.experiment_id.c_str(), r.status.c_str(),
                r.started_at.substr(0, 19).c_str());
    for (const auto& d : listed) std::printf(" %8.4g", recorded(r.parameters, d));
    std::printf(" %6lld %6lld %8s %8s %9s %8s\n", static_cast<long long>(r.packing_seed), static_cast<long long>(r.strength_seed),
                number_or_dash(r.bg_percent, "%.3f").c_str(), number_or_dash(r.peak_force_kN, "%.2f").c_str(),
                number_or_dash(r.compression_at_peak_mm, "%.3f").c_str(), number_or_dash(r.wall_s, "%.1f").c_str());
  }
}

nlohmann::ordered_json curve_json(RunDatabase& db, std::int64_t id) {
  const RecordedCurve c = recorded_curve(db, id, false);
  nlohmann::ordered_json u = nlohmann::ordered_json::array(), f = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < c.force_N.size(); ++k) u.push_back(units::m_to_mm(c.compression_m[k])), f.push_back(units::N_to_kN(c.force_N[k]));
  return {{"compression_mm", u}, {"force_kN", f}};
}

}  // namespace

void add_runs_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("runs", "Query the run database (every simulation is recorded there)");
  cmd->require_subcommand(1);

  auto lo = std::make_shared<FilterOptions>();
  auto list_json = std::make_shared<bool>(false);
  CLI::App* list = cmd->add_subcommand("list", "runs matching filters, newest first");
  add_db_option(*list, lo->db);
  add_filter_options(*list, *lo);
  list->add_flag("--json", *list_json, "print a JSON array");
  list->callback([lo, list_json] {
    RunDatabase db(existing_db(lo->db), RunDatabase::Access::read_only);
    const auto rows = list_runs(db, lo->filter());
    if (*list_json) {
      nlohmann::ordered_json out = nlohmann::ordered_json::array();
      for (const auto& r : rows) out.push_back(r.to_json());
      std::cout << out.dump(2) << "\n";
    } else {
      print_rows(rows);
    }
  });

  auto so = std::make_shared<FilterOptions>();
  auto show_id = std::make_shared<std::int64_t>(0);
  auto show_json = std::make_shared<bool>(false);
  CLI::App* show = cmd->add_subcommand("show", "everything recorded about one run, with its curve at a few displacements");
  add_db_option(*show, so->db);
  show->add_option("id", *show_id, "run id")->required();
  show->add_flag("--json", *show_json, "print one JSON object (with the whole curve)");
  show->callback([so, show_id, show_json] {
    RunDatabase db(existing_db(so->db), RunDatabase::Access::read_only);
    RunFilter f;
    f.run_id = *show_id;
    const auto rows = list_runs(db, f);
    if (rows.empty()) throw std::invalid_argument("runs show: no run " + std::to_string(*show_id) + " in " + db.file().string());
    nlohmann::ordered_json j = rows[0].to_json();
    j["curve"] = curve_json(db, *show_id);
    if (*show_json) {
      std::cout << j.dump(2) << "\n";
      return;
    }
    nlohmann::ordered_json brief = j;
    brief.erase("curve");
    std::cout << brief.dump(2) << "\n";
    const RecordedCurve c = recorded_curve(db, *show_id);
    if (c.force_N.empty()) return;
    std::printf("\n  %14s %9s\n", "compression mm", "force kN");
    const double reach = c.compression_m.back();
    for (int k = 0; k <= 8; ++k) {
      const double u = reach * k / 8.0;
      if (auto f = c.force_at(u)) std::printf("  %14.3f %9.3f\n", units::m_to_mm(u), units::N_to_kN(*f));
    }
  });

  auto sco = std::make_shared<FilterOptions>();
  auto at = std::make_shared<std::vector<double>>(std::vector<double>{1, 2, 3, 4, 5});
  auto scatter_json = std::make_shared<bool>(false);
  CLI::App* scatter = cmd->add_subcommand("scatter", "group done runs by parameter set: seeds, Bg and force spread");
  add_db_option(*scatter, sco->db);
  add_filter_options(*scatter, *sco);
  scatter->add_option("--at-mm", *at, "compressions where the force spread is given")->delimiter(',')->capture_default_str();
  scatter->add_flag("--json", *scatter_json, "print a JSON array");
  scatter->callback([sco, at, scatter_json] {
    RunDatabase db(existing_db(sco->db), RunDatabase::Access::read_only);
    RunFilter f = sco->filter();
    f.limit = 0;
    const auto groups = scatter_runs(db, f, *at);
    if (*scatter_json) {
      nlohmann::ordered_json out = nlohmann::ordered_json::array();
      for (const auto& g : groups) out.push_back(g.to_json());
      std::cout << out.dump(2) << "\n";
      return;
    }
    for (const auto& g : groups) {
      std::printf("%s  %s\n  %zu runs; Bg mean %.3f %%, sd %.3f, min %.3f, max %.3f\n", g.experiment_id.c_str(), g.parameters.dump().c_str(),
                  g.runs, g.bg_percent.mean, g.bg_percent.stddev, g.bg_percent.min, g.bg_percent.max);
      for (std::size_t k = 0; k < g.at_compression_mm.size(); ++k)
        if (g.force_kN[k].count > 0)
          std::printf("  P at %.2f mm: mean %.2f kN, sd %.2f, min %.2f, max %.2f (%zu runs)\n", g.at_compression_mm[k], g.force_kN[k].mean,
                      g.force_kN[k].stddev, g.force_kN[k].min, g.force_kN[k].max, g.force_kN[k].count);
    }
  });

  auto eo = std::make_shared<FilterOptions>();
  auto format = std::make_shared<std::string>("json");
  auto export_id = std::make_shared<std::int64_t>(-1);
  CLI::App* exp = cmd->add_subcommand("export", "runs with their curves as JSON or CSV on stdout");
  add_db_option(*exp, eo->db);
  add_filter_options(*exp, *eo);
  exp->add_option("--id", *export_id, "one run only");
  exp->add_option("--format", *format, "json or csv")->check(CLI::IsMember({"json", "csv"}))->capture_default_str();
  exp->callback([eo, format, export_id] {
    RunDatabase db(existing_db(eo->db), RunDatabase::Access::read_only);
    RunFilter f = eo->filter();
    if (*export_id >= 0) f.run_id = *export_id;
    const auto rows = list_runs(db, f);
    if (*format == "json") {
      nlohmann::ordered_json out = nlohmann::ordered_json::array();
      for (const auto& r : rows) {
        nlohmann::ordered_json j = r.to_json();
        j["curve"] = curve_json(db, r.id);
        out.push_back(j);
      }
      std::cout << out.dump(2) << "\n";
      return;
    }
    const std::vector<ParameterDeclaration> listed = listed_parameters();
    std::string header = "run_id,experiment,status";
    for (const auto& d : listed) header += "," + d.name;
    std::printf("%s,packing_seed,strength_seed,bg_percent,compression_mm,force_kN\n", header.c_str());
    for (const auto& r : rows) {
      const RecordedCurve c = recorded_curve(db, r.id, false);
      std::string values;
      for (const auto& d : listed) {
        char v[40];
        std::snprintf(v, sizeof v, ",%.17g", recorded(r.parameters, d));
        values += v;
      }
      for (std::size_t k = 0; k < c.force_N.size(); ++k)
        std::printf("%lld,%s,%s%s,%lld,%lld,%s,%.9g,%.9g\n", static_cast<long long>(r.id), r.experiment_id.c_str(), r.status.c_str(),
                    values.c_str(), static_cast<long long>(r.packing_seed), static_cast<long long>(r.strength_seed),
                    number_or_dash(r.bg_percent, "%.17g").c_str(), units::m_to_mm(c.compression_m[k]), units::N_to_kN(c.force_N[k]));
    }
  });

  auto qo = std::make_shared<std::string>();
  auto query = std::make_shared<std::string>();
  auto query_json = std::make_shared<bool>(false);
  auto limits = std::make_shared<QueryLimits>();
  CLI::App* sql = cmd->add_subcommand("sql", "one read-only SELECT (anything that writes is refused)");
  add_db_option(*sql, *qo);
  sql->add_option("query", *query, "the SELECT statement")->required();
  sql->add_flag("--json", *query_json, "print rows as JSON objects");
  sql->add_option("--timeout", limits->timeout_s, "stop the query after this many seconds")->capture_default_str()->check(positive_number());
  sql->add_option("--limit", limits->max_rows, "refuse a result of more rows than this")->capture_default_str()->check(positive_number());
  sql->callback([qo, query, query_json, limits] {
    const QueryTable t = read_only_query(existing_db(*qo), *query, *limits);
    if (*query_json) {
      nlohmann::ordered_json out = nlohmann::ordered_json::array();
      for (const auto& row : t.rows) {
        nlohmann::ordered_json o;
        for (std::size_t c = 0; c < t.columns.size(); ++c) o[t.columns[c]] = row[c];
        out.push_back(o);
      }
      std::cout << out.dump(2) << "\n";
      return;
    }
    for (std::size_t c = 0; c < t.columns.size(); ++c) std::cout << (c ? "," : "") << t.columns[c];
    std::cout << "\n";
    for (const auto& row : t.rows) {
      for (std::size_t c = 0; c < row.size(); ++c) std::cout << (c ? "," : "") << (row[c].is_string() ? row[c].get<std::string>() : row[c].dump());
      std::cout << "\n";
    }
  });
}

}  // namespace ugm::apps
