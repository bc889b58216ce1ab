// Variant `weakening repeated`: a particle fractures up to n times, softer and one sieve lower each
// time, with a fresh strength for a smaller fragment. At n = 1 it is the base model bit for bit and
// keyed as it; at n = 3 some particles of a crushing mini specimen break again and it compresses more.

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "calib/resieved_run.hpp"
#include "core/model_registry.hpp"
#include "core/repeated_weakening.hpp"
#include "tests/variant_checks.hpp"
#include "io/simulation.hpp"

namespace fs = std::filesystem;

TEST_CASE("repeated weakening: cw^k E after k fractures, a fragment of 1/sqrt(2)^k, at most n, and n = 1 is the base law", "[weakening][variants]") {
  const ugm::StiffnessReduction base(0.3);
  const ugm::RepeatedWeakening once(0.3, 1.0);
  const ugm::FractureState first{45e9, 45e9, 1, 13e-3};
  CHECK(once.after_fracture(first).modulus_Pa == base.after_fracture(first).modulus_Pa);
  CHECK_FALSE(once.after_fracture(first).may_fracture_again);
  CHECK(once.max_fractures() == 1);

  const ugm::RepeatedWeakening thrice(0.3, 3.0);
  const ugm::WeakeningOutcome a = thrice.after_fracture(first);
  CHECK(a.modulus_Pa == Approx(0.3 * 45e9));
  CHECK(a.may_fracture_again);
  CHECK(a.fragment_size_ratio == Approx(M_SQRT1_2));
  const ugm::WeakeningOutcome b = thrice.after_fracture({45e9, a.modulus_Pa, 2, 13e-3});
  CHECK(b.modulus_Pa == Approx(0.09 * 45e9));
  CHECK(b.may_fracture_again);
  CHECK(b.fragment_size_ratio == Approx(0.5));
  CHECK_FALSE(thrice.after_fracture({45e9, b.modulus_Pa, 3, 13e-3}).may_fracture_again);
  CHECK_THROWS_WITH(ugm::RepeatedWeakening(0.3, 2.5), Catch::Contains("whole number"));

  // Weibull's size effect makes the fragment stronger: (1/sqrt 2)^(-3/m).
  const ugm::WeibullFailure weibull({300e6, 3.87});
  CHECK(weibull.strength_scale_for_size(M_SQRT1_2) == Approx(std::pow(2.0, 1.5 / 3.87)));
}

TEST_CASE("a sphere fractured k times lies k classes below its own on the sieves", "[weakening][variants][breakage]") {
  const ugm::SieveSet sieves({2e-3, 4e-3, 8e-3, 16e-3});
  const ugm::NextSmallerSieveFragments fragments;
  const std::vector<double> d{12e-3, 12e-3, 12e-3, 12e-3};  // class 3 (8-16 mm)
  const auto after = ugm::sieve_after_fracture(sieves, d, std::vector<int>{0, 1, 2, 5}, fragments);
  const double v = M_PI / 6.0 * 12e-3 * 12e-3 * 12e-3;
  CHECK(after.class_volume_m3[3] == Approx(v));
  CHECK(after.class_volume_m3[2] == Approx(v));
  CHECK(after.class_volume_m3[1] == Approx(v));
  CHECK(after.class_volume_m3[0] == Approx(v));  // five fractures from class 3: the pan
}

TEST_CASE("repeated weakening on a crushing mini experiment: bit-identical and keyed as the base at n 1, more breaks and compression at n 3", "[weakening][variants][simulation]") {
  const ugm::test::MiniCrush mini = ugm::test::mini_crush("repeated", 2, 5);
  ugm::ModelParameters base;
  base.set("sigma_w_MPa", 200.0);
  ugm::ModelParameters at_base = base;
  at_base.weakening = "repeated";
  const ugm::RunResult a = ugm::test::check_nests_base_model(mini, base, at_base);
  CHECK(a.fractures.size() == a.n_fractured);  // the base model: one fracture per particle

  ugm::ModelParameters thrice = at_base;
  thrice.set("n", 3.0);
  const ugm::RunResult c = ugm::simulate(mini.experiment, thrice, mini.options);
  INFO("fractures: base " << a.fractures.size() << " events, n 3 " << c.fractures.size() << " events of " << c.n_fractured
                          << " particles; compression at Pmax " << a.compression.compression_at_peak_m << " / " << c.compression.compression_at_peak_m);
  CHECK(c.fractures.size() > c.n_fractured);  // some broke again
  CHECK(c.compression.compression_at_peak_m > a.compression.compression_at_peak_m);
  // Its fracture records, counted per particle, reproduce its sieve analysis (re-sieving checks
  // that before it answers), so a fragment rule can be screened on a repeated-fracture run too.
  ugm::ModelParameters split_rule = thrice;
  split_rule.fragments = "split";
  split_rule.set("next_sieve_share", 0.5);
  CHECK_NOTHROW(ugm::resieved(mini.experiment, c, split_rule));
}
