// The screening on a planted effect: mini data made with particles that may fracture up to 4 times
// (weakening repeated) where the base model breaks each once, screened at the base model with E,
// sigma_w and Cw as the fitted directions. Every candidate is scored from recorded-or-simulated
// runs through the objective; the planted one scores highest and its one-step estimate points to
// more fractures. Measured at K = 4: LM 4.39 (raw p 0.036, 0.18 after Holm over 5 candidates)
// against at most 1.95 for the others, so on this 100-sphere specimen the planted effect ranks
// first but is not yet flagged; the planted-effect tests of `diagnose` (issue 16) need a base fit
// and more power (the graded mini, more seeds).

#include <catch2/catch.hpp>

#include <algorithm>
#include <set>

#include "calib/candidate_screening.hpp"
#include "calib/synthetic_lab.hpp"
#include "tests/test_paths.hpp"

namespace fs = std::filesystem;

TEST_CASE("the builtin candidates: each variant's own parameter, the instrument's and the unfitted wall friction", "[diagnosis][screening]") {
  const ugm::ModelParameters base;
  const std::vector<ugm::Candidate> all = ugm::builtin_candidates(base, {"E_GPa", "sigma_w_MPa", "cw"});
  std::vector<std::string> names;
  for (const ugm::Candidate& c : all) names.push_back(c.parameter);
  for (const char* expected : {"alpha", "beta", "max_fractures", "next_sieve_share", "mu_wall", "compliance_error_mm_per_kN", "seating_offset_mm"})
    CHECK(std::find(names.begin(), names.end(), expected) != names.end());
  for (const ugm::Candidate& c : all) {
    CHECK(c.step > 0.0);
    CHECK(c.parameter != "cw");  // a fitted, shared parameter is no candidate
  }
  // An instrument candidate re-reads the record: no simulated point of its own.
  const std::vector<ugm::ModelParameters> points = ugm::screening_points(base, {"E_GPa"}, all);
  std::size_t simulated = 0;
  for (const ugm::Candidate& c : all)
    if (ugm::is_simulated_candidate(c)) simulated += 2;
  CHECK(simulated == 2 * 4);  // alpha, beta, max_fractures, mu_wall; not the instrument nor the fragment rule
  CHECK(points.size() == 1 + 2 + simulated);
  // A one-sided candidate whose second point is its base value (max_fractures 1) takes it from the
  // fit's own runs: a point fewer to simulate.
  std::set<ugm::MemoKey> distinct;
  for (const ugm::ModelParameters& p : points) distinct.insert(ugm::memo_key(p));
  CHECK(distinct.size() == points.size() - 1);
  // Two variants whose own parameters hold equal values are different points.
  ugm::ModelParameters alpha_half = base, beta_half = base;
  for (const ugm::Candidate& c : all) {
    if (c.parameter == "alpha") (alpha_half = ugm::with_candidate_variant(base, c)).set("alpha", 0.5);
    if (c.parameter == "beta") (beta_half = ugm::with_candidate_variant(base, c)).set("beta", 0.5);
  }
  CHECK(ugm::memo_key(alpha_half) != ugm::memo_key(beta_half));
  const auto with_mu_wall_fitted = ugm::builtin_candidates(base, {"E_GPa", "mu_wall"});
  CHECK(std::none_of(with_mu_wall_fitted.begin(), with_mu_wall_fitted.end(), [](const ugm::Candidate& c) { return c.parameter == "mu_wall"; }));
}

TEST_CASE("the screening scores a planted repeated fracture above every other candidate", "[diagnosis][screening][simulation]") {
  const fs::path dir = ugm::test::scratch("screening_repeated");
  ugm::SynthSpec truth = ugm::default_synth_spec(4);
  truth.parameters.set("sigma_w_MPa", 150.0);
  truth.parameters.weakening = "repeated";
  truth.parameters.set("max_fractures", 4.0);
  truth.run.cache_dir = dir / "cache";
  ugm::synthesise(ugm::load_experiment((ugm::test::fixtures / "mini_crush").string()), truth, dir / "data");
  const ugm::Experiment data = ugm::load_experiment((dir / "data").string());

  ugm::ModelParameters fit;  // the base model, which the data were not made with
  fit.set("sigma_w_MPa", 150.0);
  ugm::RunOptions run;
  run.cache_dir = dir / "cache";
  ugm::JointObjective objective(dir / "runs.sqlite", {data}, ugm::ObjectiveSpec{}, fit, 4, run, 0);
  const std::vector<std::string> fitted{"E_GPa", "sigma_w_MPa", "cw"};
  const ugm::Screening s = ugm::screen_candidates(objective, fit, fitted, ugm::builtin_candidates(fit, fitted));
  INFO(s.to_json().dump(1));
  const auto best = std::max_element(s.scores.begin(), s.scores.end(),
                                     [](const ugm::CandidateScore& a, const ugm::CandidateScore& b) { return a.test.statistic < b.test.statistic; });
  REQUIRE(best != s.scores.end());
  CHECK(best->candidate.parameter == "max_fractures");
  CHECK(best->test.step > 0.0);  // the one-step estimate points towards more fractures per particle
  CHECK(best->test.p_value < 0.1);
  for (const ugm::CandidateScore& c : s.scores)
    if (c.candidate.parameter == "next_sieve_share") CHECK(c.test.statistic == 0.0);  // without the sieves nothing sees it
  CHECK(s.base_points == 7);  // the fit and two points per fitted parameter
}
