// Variant `failure size-exponent`: the loaded volume of Weibull's law as R0^alpha. At alpha = 3 it
// is the base law bit for bit and shares its simulation key; below 3 small contacts lose strength
// against the base law (the size effect sigma_F ~ R0^(-alpha/m) flattens), so more particles break.

#include <catch2/catch.hpp>

#include <filesystem>

#include "core/model_registry.hpp"
#include "io/simulation.hpp"
#include "core/size_exponent_failure.hpp"
#include "tests/variant_checks.hpp"

namespace fs = std::filesystem;

TEST_CASE("size-exponent failure: the base law at alpha 3, the size effect R0^(-alpha/m) off it", "[failure][variants]") {
  const ugm::WeibullParameters paper{300e6, 3.87};
  const ugm::WeibullFailure base(paper);
  const ugm::SizeExponentFailure at_base(paper, 3.0);
  for (double u : {0.05, 0.5, 0.95}) CHECK(at_base.strength_factor(u) == base.strength_factor(u));
  for (double r0 : {1e-3, 3.25e-3, 6.25e-3, 8e-3}) CHECK(at_base.radius_factor(r0) == base.radius_factor(r0));

  const ugm::SizeExponentFailure flatter(paper, 2.0);
  const double r_ref = 6.25e-3;
  auto force = [](const ugm::FailureLaw& law, double u, double r0) { return ugm::critical_force_N(law.strength_factor(u), law.radius_factor(r0)); };
  // sigma_w keeps its meaning at the reference size ...
  CHECK(force(flatter, 0.5, r_ref) == Approx(force(base, 0.5, r_ref)).epsilon(1e-12));
  // ... and the failure stress F_C / R0^2 falls as R0^(-alpha/m): halving R0 raises it by 2^(2/m), not 2^(3/m).
  const double stress_ratio = (force(flatter, 0.5, r_ref / 2) / (r_ref * r_ref / 4)) / (force(flatter, 0.5, r_ref) / (r_ref * r_ref));
  CHECK(stress_ratio == Approx(std::pow(2.0, 2.0 / 3.87)).epsilon(1e-12));
  CHECK(force(flatter, 0.5, r_ref / 2) < force(base, 0.5, r_ref / 2));

  const ugm::ModelRegistry& registry = ugm::builtin_model_registry();
  CHECK(registry.make_failure_law("size-exponent", {})->parameters().at("alpha") == 3.0);
  CHECK_THROWS_WITH(registry.make_failure_law("size-exponent", {{"alpha", 0.0}}), Catch::Contains("alpha = 0"));
}

TEST_CASE("size-exponent failure on a crushing mini experiment: bit-identical and keyed as the base at alpha 3, more fractures below", "[failure][variants][simulation]") {
  const ugm::test::MiniCrush mini = ugm::test::mini_crush("size_exponent", 2, 3);
  const ugm::Experiment& experiment = mini.experiment;
  const ugm::RunOptions& options = mini.options;
  ugm::ModelParameters base;
  base.set("sigma_w_MPa", 250.0);
  ugm::ModelParameters at_base = base;
  at_base.failure = "size-exponent";
  const ugm::RunResult a = ugm::test::check_nests_base_model(mini, base, at_base);

  // The 10 mm spheres meet at R0 = 2.5 mm, below the 6.25 mm reference: at alpha 1.5 their median
  // strength is about 30 % below the base law's.
  ugm::ModelParameters flatter = at_base;
  flatter.set("alpha", 1.5);
  CHECK(ugm::simulation_key(experiment, flatter, options) != ugm::simulation_key(experiment, base, options));
  const ugm::RunResult c = ugm::simulate(experiment, flatter, options);
  INFO("fractured: base " << a.n_fractured << ", alpha 1.5 " << c.n_fractured);
  CHECK(c.n_fractured > a.n_fractured);
}
