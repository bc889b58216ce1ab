// The sieve masses as data: with use_sieves the objective holds one residual per size class (the
// change of its retained share) beside Bg. Data made with a fragment rule that Bg cannot see
// (split fragments) are fitted by that rule and missed by the base model in the sieves only.

#include <catch2/catch.hpp>

#include "calib/objective.hpp"
#include "calib/synthetic_lab.hpp"
#include "tests/test_paths.hpp"

namespace {
double sum_of_squares_named(const ugm::Residuals& r, const std::string& prefix) {
  double s = 0.0;
  for (std::size_t k = 0; k < r.values.size(); ++k)
    if (r.names[k].rfind(prefix, 0) == 0) s += r.values[k] * r.values[k];
  return s;
}
}  // namespace

TEST_CASE("sieve residuals see where fragments went, which Bg does not", "[objective][sieves][fragments]") {
  const std::filesystem::path dir = ugm::test::scratch("sieve_residuals");
  const ugm::Experiment definition = ugm::load_experiment((ugm::test::fixtures / "mini_crush").string());
  ugm::SynthSpec spec = ugm::default_synth_spec(2);
  spec.parameters.set("sigma_w_MPa", 200.0);
  spec.parameters.fragments = "split";
  spec.parameters.set("f", 0.3);
  spec.run.cache_dir = dir / "cache";
  ugm::synthesise(definition, spec, dir / "data");
  const ugm::Experiment data = ugm::load_experiment((dir / "data").string());

  ugm::ObjectiveSpec objective;
  objective.use_sieves = true;
  const ugm::MeasuredTargets targets = ugm::measured_targets(data, objective, 2);
  // 10 mm spheres sit on the 8 mm sieve (class 8); every class from there down to the pan counts.
  REQUIRE(targets.sieve_classes.size() == 9);
  CHECK(targets.sieve_classes.front() == 0);
  CHECK(targets.sieve_change_mean_percent.back() < 0.0);   // what broke left the 8 mm sieve ...
  CHECK(targets.sieve_change_mean_percent.front() > 0.0);  // ... and some of it reached the pan

  // The same specimens simulated with the rule that made the data, and with the base model's.
  auto runs_of = [&](const ugm::ModelParameters& p) {
    std::vector<ugm::RunResult> runs;
    for (std::size_t k = 0; k < spec.packing_seeds.size(); ++k) {
      ugm::RunOptions run = spec.run;
      run.packing_seed = spec.packing_seeds[k];
      run.strength_seed = spec.strength_seeds[k];
      runs.push_back(ugm::simulate(definition, p, run));
    }
    return runs;
  };
  ugm::ModelParameters base;
  base.set("sigma_w_MPa", 200.0);
  const ugm::Residuals right = ugm::residuals(targets, objective, runs_of(spec.parameters));
  const ugm::Residuals wrong = ugm::residuals(targets, objective, runs_of(base));
  INFO("sieve chi-square: the rule that made the data " << sum_of_squares_named(right, "sieve") << ", the base model's "
                                                       << sum_of_squares_named(wrong, "sieve"));
  CHECK(sum_of_squares_named(right, "sieve") < 1.0);   // only the balance's rounding and the sieving loss differ
  CHECK(sum_of_squares_named(wrong, "sieve") > 10.0);
  CHECK(sum_of_squares_named(right, "Bg") == Approx(sum_of_squares_named(wrong, "Bg")));  // Bg cannot tell them apart
  CHECK(objective.to_json().contains("sieves"));
  CHECK_FALSE(ugm::ObjectiveSpec().to_json().contains("sieves"));  // earlier fits' objective reads as it did
}
