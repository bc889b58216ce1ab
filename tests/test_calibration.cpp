// The inverse analysis: it recovers parameters that made synthetic data (within the intervals it
// reports), and it says so when the data cannot see a parameter.

#include <catch2/catch.hpp>

#include <filesystem>

#include "calib/calibration.hpp"
#include "calib/paper_procedure.hpp"
#include "calib/sqlite_handle.hpp"
#include "calib/synthetic_lab.hpp"

#include "tests/test_paths.hpp"

namespace fs = std::filesystem;

namespace {

using ugm::test::fixtures;

fs::path fit_scratch(const std::string& name) { return ugm::test::scratch("fit_" + name); }

// Four synthetic repetitions of mini_crush at E 30 GPa, sigma_w 220 MPa, Cw 0.5 (not the defaults).
ugm::Experiment mini_crush_data(const fs::path& dir) {
  ugm::SynthSpec truth = ugm::default_synth_spec(4);
  truth.parameters.set("E_GPa", 30.0);
  truth.parameters.set("sigma_w_MPa", 220.0);
  truth.parameters.set("cw", 0.5);
  truth.run.cache_dir = dir / "cache";
  // packing-v2's single pour, in the data and in the fit (below): with the laboratory-like
  // preparation of the 50 mm test mould (4 layers one sphere deep) the same fit leaves Cw not
  // identifiable at 8 seeds (measured: 0.37 for 0.5), while E and sigma_w are recovered.
  truth.run.preparation = ugm::PreparationSpec::legacy();
  ugm::synthesise(ugm::load_experiment((fixtures / "mini_crush").string()), truth, dir / "data");
  return ugm::load_experiment((dir / "data").string());
}

}  // namespace

TEST_CASE("first crossings of force levels ignore the drops after them", "[fit]") {
  // 0 -> 10 kN over 1 mm, a drop to 4 kN, then up to 20 kN at 3 mm.
  const std::vector<double> u{0.0, 1e-3, 1.1e-3, 3e-3}, f{0.0, 10e3, 4e3, 20e3};
  CHECK(*ugm::first_crossing(u, f, 5e3) == Approx(0.5e-3));
  CHECK(*ugm::first_crossing(u, f, 10e3) == Approx(1e-3));
  CHECK(*ugm::first_crossing(u, f, 15e3) == Approx(1.1e-3 + 1.9e-3 * 11.0 / 16.0));
  CHECK_FALSE(ugm::first_crossing(u, f, 25e3).has_value());
}

TEST_CASE("a fit recovers E, sigma_w and Cw that made synthetic data", "[fit][slow]") {
  const fs::path dir = fit_scratch("recovery");
  const ugm::Experiment data = mini_crush_data(dir);

  ugm::FitSpec spec;
  spec.fit = {"E_GPa", "sigma_w_MPa", "cw"};  // start: the paper's 45 GPa, 300 MPa, 0.3
  spec.seeds = 8;  // with 4, Cw is not told apart from sigma_w on this small specimen
  spec.max_evals = 40;
  spec.run.cache_dir = dir / "cache";
  spec.run.preparation = ugm::PreparationSpec::legacy();  // as the data were made
  const ugm::FitResult fit = ugm::run_fit(dir / "runs.sqlite", data, spec);
  for (const auto& [name, value] : {std::pair{"E_GPa", 30.0}, std::pair{"sigma_w_MPa", 220.0}, std::pair{"cw", 0.5}}) {
    INFO(name << ": " << fit.json["parameters"][name].dump());
    const auto& p = fit.json["parameters"][name];
    REQUIRE(p["identifiable"].get<bool>());  // among others: its 95 % interval is narrower than its bounds
    CHECK(p["ci95"][0].get<double>() <= value);
    CHECK(p["ci95"][1].get<double>() >= value);
  }
  // E and sigma_w get an interval, not a shrug. Cw is weakly seen (it trades off with sigma_w, whose
  // Bg it barely moves): its interval only has to be narrower than its bounds, which "identifiable" says.
  CHECK(fit.json["parameters"]["E_GPa"]["stderr"].get<double>() < 0.35 * 30.0);
  CHECK(fit.json["parameters"]["sigma_w_MPa"]["stderr"].get<double>() < 0.35 * 220.0);
}

TEST_CASE("a Gauss-Newton fit finds E and sigma_w within its budget of points and adds one mirror point per parameter for its uncertainty", "[fit][slow]") {
  const fs::path dir = fit_scratch("recovery_gauss_newton");
  const ugm::Experiment data = mini_crush_data(dir);
  ugm::FitSpec spec;
  spec.fit = {"E_GPa", "sigma_w_MPa"};  // from the paper's 45 GPa, 300 MPa; Cw as the data were made
  spec.start.set("cw", 0.5);
  spec.algorithm = "gauss-newton";
  spec.seeds = 4;
  spec.max_evals = ugm::default_max_evals(spec.algorithm, spec.fit.size());
  REQUIRE(spec.max_evals == 15);  // the start, its Jacobian, up to four iterations
  spec.run.cache_dir = dir / "cache";
  spec.run.preparation = ugm::PreparationSpec::legacy();
  const ugm::FitResult fit = ugm::run_fit(dir / "runs.sqlite", data, spec);
  for (const auto& [name, value] : {std::pair{"E_GPa", 30.0}, std::pair{"sigma_w_MPa", 220.0}}) {
    INFO(name << ": " << fit.json["parameters"][name].dump());
    const auto& p = fit.json["parameters"][name];
    REQUIRE(p["identifiable"].get<bool>());
    CHECK(p["ci95"][0].get<double>() <= value);
    CHECK(p["ci95"][1].get<double>() >= value);
  }
  // Every point is paid once: the uncertainty's central differences take the search's last forward
  // points as they are and add their mirrors, n points more.
  CHECK(fit.evaluations <= 15);
  CHECK(fit.runs_simulated == (fit.evaluations + 2) * 4);
  CHECK(fit.json["dem_runs"].get<int>() == (fit.evaluations + 2) * 4);
  CHECK(fit.json["uncertainty_method"].get<std::string>().find("central differences (one side the Gauss-Newton search's last forward point)") !=
        std::string::npos);
  CHECK(fit.best.value("E_GPa") != 45.0);  // it moved from the start
}

TEST_CASE("a parameter the data cannot see is reported as not identifiable", "[fit][slow]") {
  const fs::path dir = fit_scratch("identifiability");
  ugm::SynthSpec truth = ugm::default_synth_spec(3);
  truth.run.cache_dir = dir / "cache";
  ugm::synthesise(ugm::load_experiment((fixtures / "mini_no_break").string()), truth, dir / "data");
  const ugm::Experiment data = ugm::load_experiment((dir / "data").string());
  ugm::FitSpec spec;
  spec.fit = {"E_GPa", "sigma_w_MPa"};
  spec.start.set("E_GPa", 35.0);
  spec.seeds = 2;
  spec.max_evals = 20;
  spec.objective.use_bg = false;  // nothing breaks, so there is no Bg to speak of
  spec.run.cache_dir = dir / "cache";
  const ugm::FitResult fit = ugm::run_fit(dir / "runs.sqlite", data, spec);
  CHECK_FALSE(fit.json["parameters"]["sigma_w_MPa"]["identifiable"].get<bool>());
  CHECK(fit.json["parameters"]["sigma_w_MPa"]["ci95"].is_null());
  // Not a wide interval but the reason itself: no residual moves with sigma_w when nothing breaks.
  CHECK(fit.json["warnings"].dump().find("sigma_w_MPa is not identifiable from these data: changing it by") != std::string::npos);
  CHECK(fit.json["warnings"].dump().find("changes no residual at all") != std::string::npos);
  // (E is only weakly seen below 1.2 kN, where seating dominates; the test makes no claim on it.)
}

TEST_CASE("m from seed scatter interpolates log(sd) in m and says when the spread lies outside", "[fit][paper]") {
  const std::vector<double> m{2.0, 4.0, 8.0}, sd{0.8, 0.2, 0.1};
  // log 0.4 lies halfway between log 0.8 and log 0.2.
  CHECK(ugm::m_for_scatter(m, sd, 0.4).estimate == Approx(3.0));
  CHECK(ugm::m_for_scatter(m, sd, 0.2).estimate == Approx(4.0));
  CHECK(ugm::m_for_scatter({8.0, 2.0, 4.0}, {0.1, 0.8, 0.2}, 0.4).estimate == Approx(3.0));  // order does not matter
  const ugm::MFromScatter wide = ugm::m_for_scatter(m, sd, 1.5);
  CHECK(wide.below);
  CHECK(wide.estimate == 2.0);
  const ugm::MFromScatter narrow = ugm::m_for_scatter(m, sd, 0.05);
  CHECK(narrow.above);
  CHECK(narrow.estimate == 8.0);
}

TEST_CASE("the paper's staged procedure fits E without breakage, then sigma_w and Cw, then reports m", "[fit][paper][slow]") {
  const fs::path dir = fit_scratch("paper");
  const ugm::Experiment data = mini_crush_data(dir);

  ugm::PaperProcedureSpec spec;
  spec.base.seeds = 4;
  spec.base.max_evals = 25;
  spec.base.run.cache_dir = dir / "cache";
  spec.initial_part_kN = 3.0;
  spec.m_candidates = {2.0, 6.0};
  const ugm::FitResult fit = ugm::run_paper_procedure(dir / "runs.sqlite", data, spec);
  INFO(fit.json["parameters"].dump());
  REQUIRE(fit.json["stages"].size() == 3);
  // Stage 1 ran with breakage off and stopped at the end of the initial part.
  ugm::SqliteConnection db(dir / "runs.sqlite", ugm::SqliteConnection::Mode::read_only);
  ugm::Statement q = db.prepare(
      "SELECT count(*), max(n_fractured), max(peak_force_kN) FROM runs WHERE status = 'done' AND parameters_json LIKE '%\"breakage\":false%'");
  REQUIRE(q.step());
  CHECK(q.integer(0) >= 4);
  CHECK(q.integer(1) == 0);
  CHECK(q.real(2) < 3.5);
  // E came from stage 1 alone, and the joint interval at the staged answer covers the truth.
  CHECK(fit.json["parameters"]["E_GPa"]["value"].get<double>() == fit.json["stages"][0]["parameters"]["E_GPa"]["value"].get<double>());
  const auto& E = fit.json["parameters"]["E_GPa"];
  REQUIRE(E["identifiable"].get<bool>());
  CHECK(E["ci95"][0].get<double>() <= 30.0);
  CHECK(E["ci95"][1].get<double>() >= 30.0);
  // The m stage simulated K seeds at each candidate and set their Bg scatter against the measured one.
  const auto& m = fit.json["m_from_seed_scatter"];
  REQUIRE(m["candidates"].size() == 2);
  for (const auto& c : m["candidates"]) CHECK(c["run_ids"].size() == 4);
  CHECK(m["measured_bg_sd_percent"].get<double>() > 0.0);
  CHECK(fit.json["parameters"]["m"]["value"].get<double>() == 3.87);  // the set keeps the m its sigma_w was fitted at
}

TEST_CASE("a fit refuses bad input before any simulation", "[fit]") {
  const fs::path dir = fit_scratch("bad_input");
  const ugm::Experiment no_data = ugm::load_experiment((fixtures / "mini_equal").string());
  ugm::FitSpec spec;
  spec.fit = {"E_GPa"};
  spec.run.cache_dir = dir / "cache";
  CHECK_THROWS_WITH(ugm::run_fit(dir / "runs.sqlite", no_data, spec), Catch::Contains("no repetitions"));
  const ugm::Experiment data = ugm::load_experiment((fixtures / "handmade_lab").string());
  ugm::FitSpec outside = spec;
  outside.bounds["E_GPa"] = {50.0, 80.0};
  CHECK_THROWS_WITH(outside.validate(), Catch::Contains("E_GPa = 45 lies outside its bounds [50, 80]"));
  ugm::FitSpec algorithm = spec;
  algorithm.algorithm = "simplex-magic";
  CHECK_THROWS_WITH(algorithm.validate(), Catch::Contains("'simplex-magic': unknown") && Catch::Contains("bobyqa"));
  ugm::FitSpec name = spec;
  name.fit = {"youngs"};
  CHECK_THROWS_WITH(name.validate(), Catch::Contains("unknown parameter 'youngs'"));
  ugm::FitSpec no_seeds = spec;
  no_seeds.seeds = 0;
  CHECK_THROWS_WITH(no_seeds.validate(), Catch::Contains("--seeds 0"));
  CHECK_FALSE(fs::exists(dir / "cache"));  // nothing was simulated
}

TEST_CASE("a joint fit adds the experiments' residuals and their information", "[fit][slow]") {
  // The same measurements under two ids: the joint objective is each one's residuals twice, so at
  // the same point the objective doubles and J^T J doubles, and each standard error shrinks by
  // sqrt(2) times the ratio of the chi2/dof scales (which may only widen an interval).
  const fs::path dir = fit_scratch("joint");
  const ugm::Experiment a = mini_crush_data(dir);
  ugm::Experiment b = a;
  b.id = a.id + "_again";
  ugm::FitSpec spec;
  spec.fit = {"E_GPa", "sigma_w_MPa"};
  spec.seeds = 2;
  spec.max_evals = 0;  // the start point's uncertainty only: both fits stand at the same point
  spec.run.cache_dir = dir / "cache";
  spec.run.preparation = ugm::PreparationSpec::legacy();
  const ugm::FitResult single = ugm::run_fit(dir / "runs.sqlite", a, spec);
  const ugm::FitResult joint = ugm::run_fit(dir / "runs.sqlite", std::vector<ugm::Experiment>{a, b}, spec);

  CHECK(joint.json["experiment"] == a.id + "_and_" + b.id);
  CHECK(joint.json["experiments"].size() == 2);
  REQUIRE(joint.json["by_experiment"].size() == 2);
  CHECK_FALSE(joint.json.contains("measured"));  // per experiment only, never one experiment's as the whole
  REQUIRE(joint.experiments.size() == 2);
  CHECK(joint.experiments[1].experiment == b.id);
  const auto& rs = single.json["residuals"];
  const auto& rj = joint.json["residuals"];
  REQUIRE(rj.size() == 2 * rs.size());
  for (std::size_t k = 0; k < rs.size(); ++k) {
    CHECK(rj[k]["name"].get<std::string>() == a.id + ": " + rs[k]["name"].get<std::string>());
    CHECK(rj[k + rs.size()]["name"].get<std::string>() == b.id + ": " + rs[k]["name"].get<std::string>());
    CHECK(rj[k]["value"].get<double>() == rs[k]["value"].get<double>());
    CHECK(rj[k + rs.size()]["value"].get<double>() == rs[k]["value"].get<double>());
  }
  CHECK(joint.json["objective"].get<double>() == Approx(2.0 * single.json["objective"].get<double>()));
  const double scale_single = std::max(1.0, single.json["chi2_per_dof"].get<double>());
  const double scale_joint = std::max(1.0, joint.json["chi2_per_dof"].get<double>());
  for (const char* name : {"E_GPa", "sigma_w_MPa"}) {
    INFO(name << ": single " << single.json["parameters"][name].dump() << ", joint " << joint.json["parameters"][name].dump());
    REQUIRE(single.json["parameters"][name]["stderr"].is_number());
    REQUIRE(joint.json["parameters"][name]["stderr"].is_number());
    CHECK(joint.json["parameters"][name]["stderr"].get<double>() ==
          Approx(single.json["parameters"][name]["stderr"].get<double>() / std::sqrt(2.0) * std::sqrt(scale_joint / scale_single)));
  }
  // Every run of the joint fit's optimum was recorded once per experiment and seed.
  CHECK(joint.json["optimum_run_ids"].size() == 4);
  CHECK_THROWS_WITH(ugm::run_fit(dir / "runs.sqlite", std::vector<ugm::Experiment>{a, a}, spec), Catch::Contains("given twice"));
}
