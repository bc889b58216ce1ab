// The signature of a fit's misfit, observable by observable and group by group: data the model
// made at the same parameters miss nowhere beyond the noise; the same data against a model with E
// a quarter of the truth miss on the curve first; the parameters' uncertainty, propagated, widens
// the noise and shrinks every z. And the held-out comparison of two models on the same seeds has a
// jackknife interval over them, from two seeds on.

#include <catch2/catch.hpp>

#include <cmath>

#include "calib/calibration.hpp"
#include "calib/held_out_misfit.hpp"
#include "calib/misfit_signature.hpp"
#include "calib/synthetic_lab.hpp"
#include "tests/test_paths.hpp"

namespace fs = std::filesystem;

TEST_CASE("misfit signature: nothing beyond the noise at the truth, the curve when E is far off, less with E's uncertainty", "[diagnosis][signature][simulation]") {
  const fs::path dir = ugm::test::scratch("misfit_signature");
  ugm::SynthSpec truth = ugm::default_synth_spec(4);
  truth.parameters.set("sigma_w_MPa", 220.0);
  truth.run.cache_dir = dir / "cache";
  ugm::synthesise(ugm::load_experiment((ugm::test::fixtures / "mini_crush").string()), truth, dir / "data");
  const ugm::Experiment data = ugm::load_experiment((dir / "data").string());

  ugm::FitSpec seeds;
  seeds.seeds = 4;  // seeds 1-4 against the data's 101-104
  seeds.run = truth.run;
  const ugm::ModelParameters at_truth = truth.parameters;
  const ugm::SeedRuns base = ugm::simulate_seeds(dir / "runs.sqlite", data, at_truth, seeds);
  const ugm::ObjectiveSpec objective;
  const ugm::MisfitSignature right = ugm::misfit_signature(data, objective, base.runs, {}, Eigen::MatrixXd(0, 0));
  INFO(right.to_json().dump(1));
  // The objective's 10 levels, Bg and the sieve classes from the coarsest with material to the pan.
  REQUIRE(right.observables.size() >= 12);
  CHECK(right.observables.front().name.rfind("u at ", 0) == 0);
  CHECK(right.observables[10].name == "Bg");
  // Equal spheres break into the next class only: the two classes that move are Bg again, so the
  // sieves are no test of their own here (mini_graded's are, in the diagnosis tests).
  REQUIRE(right.groups.size() == 2);
  CHECK(right.groups[0].name == "the curve");
  CHECK(right.groups[0].dof == 10);
  CHECK(right.groups[1].name == "Bg");
  CHECK(right.beyond_noise().empty());
  CHECK(right.verdict().find("mini_crush: no misfit beyond the noise: the curve (chi2") == 0);

  ugm::ModelParameters soft = at_truth;
  soft.set("E_GPa", 12.0);
  const ugm::SeedRuns soft_runs = ugm::simulate_seeds(dir / "runs.sqlite", data, soft, seeds);
  const ugm::MisfitSignature wrong = ugm::misfit_signature(data, objective, soft_runs.runs, {}, Eigen::MatrixXd(0, 0));
  INFO(wrong.verdict());
  // A softer specimen compresses more at every level: the curve misses first (at E 12 GPa its
  // contacts also break differently, so Bg and the sieves may follow).
  const std::vector<std::string> missed = wrong.beyond_noise();
  REQUIRE_FALSE(missed.empty());
  CHECK(missed.front() == "the curve");
  for (const ugm::GroupTest& g : wrong.groups) CHECK(wrong.groups[0].p_value <= g.p_value);
  for (std::size_t i = 0; i < 10; ++i) CHECK(wrong.observables[i].test.simulated > wrong.observables[i].test.measured);
  CHECK(wrong.verdict().find("misses beyond the noise in the curve (chi2") != std::string::npos);

  // E's uncertainty, 10 GPa, propagated through a +3 GPa shift on the same seeds.
  ugm::ModelParameters stiffer = soft;
  stiffer.set("E_GPa", 15.0);
  const ugm::SeedRuns shifted = ugm::simulate_seeds(dir / "runs.sqlite", data, stiffer, seeds);
  Eigen::MatrixXd covariance(1, 1);
  covariance << 100.0;
  const ugm::MisfitSignature uncertain = ugm::misfit_signature(data, objective, soft_runs.runs, {{"E_GPa", 3.0, shifted.runs, {}}}, covariance);
  for (std::size_t i = 0; i < 10; ++i) {
    CHECK(uncertain.observables[i].test.parameter_sd > 0.0);
    CHECK(std::abs(uncertain.observables[i].test.z()) < std::abs(wrong.observables[i].test.z()));
  }
  CHECK(uncertain.groups[0].statistic < wrong.groups[0].statistic);
  // A central difference whose point behind is the base itself is that forward one, to the bit.
  const ugm::MisfitSignature central =
      ugm::misfit_signature(data, objective, soft_runs.runs, {{"E_GPa", 3.0, shifted.runs, soft_runs.runs}}, covariance);
  for (std::size_t i = 0; i < uncertain.observables.size(); ++i)
    CHECK(central.observables[i].test.parameter_sd == uncertain.observables[i].test.parameter_sd);
  CHECK(central.groups[0].statistic == uncertain.groups[0].statistic);
  CHECK_THROWS_WITH(ugm::misfit_signature(data, objective, soft_runs.runs, {{"E_GPa", 3.0, shifted.runs, {}}}, Eigen::MatrixXd(2, 2)),
                    Catch::Contains("1 parameter shifts for a covariance of 2 x 2"));

  // The true E predicts the data better than E 12 GPa, on the same seeds: the held-out comparison's
  // gain, with its jackknife interval over the seeds. Two seeds have one too (each seed's gain, t on
  // one degree of freedom), wider than four's; it once was the gain alone at both ends.
  const std::vector<ugm::RunResult> soft_two(soft_runs.runs.begin(), soft_runs.runs.begin() + 2);
  const std::vector<ugm::RunResult> true_two(base.runs.begin(), base.runs.begin() + 2);
  const ugm::HeldOutComparison four = ugm::compare_held_out(data, data, objective, soft_runs.runs, base.runs, {"mini_crush"});
  const ugm::HeldOutComparison two = ugm::compare_held_out(data, data, objective, soft_two, true_two, {"mini_crush"});
  INFO(four.to_json().dump() << "\n" << two.to_json().dump());
  for (const ugm::HeldOutComparison* h : {&four, &two}) {
    CHECK(h->chi2_gain > 0.0);
    CHECK(h->gain_low < h->chi2_gain);
    CHECK(h->gain_high > h->chi2_gain);
    CHECK(h->chi2_gain - h->gain_low == Approx(h->gain_high - h->chi2_gain));
  }
  CHECK(two.gain_high - two.gain_low > four.gain_high - four.gain_low);
}
