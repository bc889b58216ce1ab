// A candidate whose difference point fails on one seed (in the power study: max_fractures' point
// failing the rate check on one of four seeds) is screened from the seed pairs that ran at both of
// its points, says which pair it left out, and is "not screened" only when fewer than two remain.
// The failure is made by a run farm that records the chosen runs as failed, as a real failure is
// recorded; every other run is simulated as ever.

#include <catch2/catch.hpp>

#include <algorithm>
#include <functional>

#include "calib/candidate_screening.hpp"
#include "calib/run_database.hpp"
#include "calib/synthetic_lab.hpp"
#include "tests/failing_farm.hpp"
#include "tests/test_paths.hpp"

namespace fs = std::filesystem;

namespace {

const ugm::CandidateScore& score_of(const ugm::Screening& s, const std::string& parameter) {
  const auto it = std::find_if(s.scores.begin(), s.scores.end(), [&](const ugm::CandidateScore& c) { return c.candidate.parameter == parameter; });
  REQUIRE(it != s.scores.end());
  return *it;
}

}  // namespace

TEST_CASE("a candidate whose difference point fails on one seed is screened from the other seed pairs", "[diagnosis][screening][simulation]") {
  const fs::path dir = ugm::test::scratch("screening_failed_seed");
  ugm::SynthSpec truth = ugm::default_synth_spec(3);
  truth.parameters.set("sigma_w_MPa", 150.0);
  truth.run.cache_dir = dir / "cache";
  ugm::synthesise(ugm::load_experiment((ugm::test::fixtures / "mini_crush").string()), truth, dir / "data");
  const ugm::Experiment data = ugm::load_experiment((dir / "data").string());

  ugm::ModelParameters fit;
  fit.set("sigma_w_MPa", 150.0);
  ugm::RunOptions run;
  run.cache_dir = dir / "cache";
  const std::vector<std::string> fitted{"E_GPa"};
  std::vector<ugm::Candidate> candidates;
  for (const ugm::Candidate& c : ugm::builtin_candidates(fit, fitted))
    if (c.parameter == "alpha" || c.parameter == "mu_wall") candidates.push_back(c);
  REQUIRE(candidates.size() == 2);
  const double alpha_step = candidates[0].parameter == "alpha" ? candidates[0].step : candidates[1].step;
  const double alpha_base = ugm::with_candidate_variant(fit, candidates[0].parameter == "alpha" ? candidates[0] : candidates[1]).value("alpha");

  // alpha's upper point fails on seed pair 2 (of 3); with `every_seed`, on all of them.
  auto alpha_ahead = [&](const ugm::FarmTask& t, bool every_seed) {
    const ugm::ModelParameters& p = *t.parameters;
    return p.failure != fit.failure && p.value("alpha") > alpha_base + 0.5 * alpha_step && (every_seed || t.options.packing_seed == 2);
  };
  ugm::test::FailingFarm one_seed([&](const ugm::FarmTask& t) { return alpha_ahead(t, false); });
  const fs::path db = dir / "runs.sqlite";
  ugm::JointObjective with_failure({db, &one_seed}, {data}, ugm::ObjectiveSpec{}, fit, 3, run, 1);
  const ugm::Screening partial = ugm::screen_candidates(with_failure, fit, fitted, candidates, 0.10);
  INFO(partial.to_json().dump(1));
  const ugm::CandidateScore& alpha = score_of(partial, "alpha");
  CHECK(alpha.not_screened.empty());
  REQUIRE(alpha.seeds_left_out.size() == 1);
  CHECK(alpha.seeds_left_out[0].find("seed pair (2, 2)") != std::string::npos);
  CHECK(alpha.sensitivity.norm() > 0.0);
  CHECK(std::isfinite(alpha.test.statistic));
  CHECK(score_of(partial, "mu_wall").seeds_left_out.empty());

  // The same screening with nothing failing (the failed run is simulated now; the rest is reused):
  // mu_wall's score is the same, and alpha's derivative points the same way.
  ugm::JointObjective whole(db, {data}, ugm::ObjectiveSpec{}, fit, 3, run, 1);
  const ugm::Screening full = ugm::screen_candidates(whole, fit, fitted, candidates, 0.10);
  CHECK(score_of(full, "mu_wall").test.statistic == Approx(score_of(partial, "mu_wall").test.statistic).epsilon(1e-9));
  CHECK(score_of(full, "alpha").seeds_left_out.empty());
  const Eigen::VectorXd& a = score_of(full, "alpha").sensitivity;
  CHECK(a.dot(alpha.sensitivity) / (a.norm() * alpha.sensitivity.norm()) > 0.5);

  // alpha's point ahead failing on every seed (a larger step, so a point not yet recorded): too few
  // pairs are left, so alpha is not screened and says why; mu_wall is screened as ever.
  for (ugm::Candidate& c : candidates)
    if (c.parameter == "alpha") c.step *= 2.0;
  ugm::test::FailingFarm every_seed([&](const ugm::FarmTask& t) { return alpha_ahead(t, true); });
  ugm::JointObjective all_fail({db, &every_seed}, {data}, ugm::ObjectiveSpec{}, fit, 3, run, 1);
  const ugm::Screening none = ugm::screen_candidates(all_fail, fit, fitted, candidates, 0.10);
  CHECK(score_of(none, "alpha").not_screened.find("0 of 3 seed pairs ran at both points") != std::string::npos);
  CHECK(score_of(none, "mu_wall").not_screened.empty());
  CHECK(score_of(none, "mu_wall").test.statistic == Approx(score_of(full, "mu_wall").test.statistic).epsilon(1e-9));
}
