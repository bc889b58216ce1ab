// Variant `fragments split`: a share f to the next smaller sieve, the rest halving per sieve below,
// the pan keeping what is left. At f = 1 it is the base model bit for bit and keyed as it; below,
// fines appear in the after-test sieve masses; Bg (the volume that left its class) and the DEM are
// untouched.

#include <catch2/catch.hpp>

#include <filesystem>
#include <numeric>

#include "calib/resieved_run.hpp"
#include "core/model_registry.hpp"
#include "io/simulation.hpp"
#include "core/split_fragments.hpp"
#include "tests/variant_checks.hpp"

namespace fs = std::filesystem;

TEST_CASE("split fragments: f to the next sieve, the rest halving below, the volume conserved", "[fragments][variants]") {
  const ugm::SieveSet sieves({2e-3, 4e-3, 8e-3, 16e-3});  // classes: pan, 2-4, 4-8, 8-16, over 16
  const double d = 12e-3, volume = M_PI / 6.0 * d * d * d;  // on the 8 mm sieve: class 3
  auto analysis_of = [&](const ugm::FragmentModel& model) {
    ugm::SieveAnalysis a{std::vector<double>(sieves.class_count(), 0.0)};
    model.add_fragments(sieves, sieves.size_class(d), volume, a);
    return a.class_volume_m3;
  };
  const std::vector<double> base = analysis_of(ugm::NextSmallerSieveFragments());
  CHECK(analysis_of(ugm::SplitFragments(1.0)) == base);

  const std::vector<double> split = analysis_of(ugm::SplitFragments(0.6));
  CHECK(split[3] == 0.0);
  CHECK(split[2] == Approx(0.6 * volume));
  CHECK(split[1] == Approx(0.2 * volume));  // half of the 0.4 left
  CHECK(split[0] == Approx(0.2 * volume));  // the pan keeps the rest
  CHECK(std::accumulate(split.begin(), split.end(), 0.0) == Approx(volume).epsilon(1e-14));

  // From the finest sieve everything goes to the pan, as in the base model.
  ugm::SieveAnalysis fine{std::vector<double>(sieves.class_count(), 0.0)};
  ugm::SplitFragments(0.3).add_fragments(sieves, sieves.size_class(3e-3), M_PI / 6.0 * 27e-9, fine);
  CHECK(fine.class_volume_m3[0] == Approx(M_PI / 6.0 * 27e-9));

  CHECK(ugm::builtin_model_registry().make_fragment_model("split", {})->parameters().at("next_sieve_share") == 1.0);
  CHECK_THROWS_WITH(ugm::builtin_model_registry().make_fragment_model("split", {{"next_sieve_share", 1.5}}), Catch::Contains("1.5"));
}

TEST_CASE("split fragments on a crushing mini experiment: the base at f 1, fines below it, the same curve and Bg", "[fragments][variants][simulation]") {
  const ugm::test::MiniCrush mini = ugm::test::mini_crush("split_fragments", 2, 3);
  ugm::ModelParameters base;
  base.set("sigma_w_MPa", 200.0);
  ugm::ModelParameters at_base = base;
  at_base.fragments = "split";
  const ugm::RunResult a = ugm::test::check_nests_base_model(mini, base, at_base);
  ugm::ModelParameters split = at_base;
  split.set("f", 0.4);
  CHECK(ugm::simulation_key(mini.experiment, split, mini.options) != ugm::simulation_key(mini.experiment, base, mini.options));
  const ugm::RunResult c = ugm::simulate(mini.experiment, split, mini.options);
  REQUIRE(a.n_fractured > 0);
  CHECK(c.compression.curve.size() == a.compression.curve.size());
  CHECK(c.compression.peak_force_N == a.compression.peak_force_N);
  CHECK(c.n_fractured == a.n_fractured);
  CHECK(c.bg_percent == Approx(a.bg_percent).epsilon(1e-12));
  // The base model puts the fractured 10 mm spheres on the 4 mm sieve; f 0.4 leaves 40 % there
  // and the rest below, down to the pan.
  const std::size_t next = 7;  // sieves 0.063 ... 22.4 mm: class k is retained on sieve k - 1, class 7 on 4 mm
  REQUIRE(a.sieves_mm.at(next - 1) == 4.0);
  const double moved = a.retained_after_percent[next] - a.retained_before_percent[next];
  REQUIRE(moved > 0.0);
  CHECK(c.retained_after_percent[next] - c.retained_before_percent[next] == Approx(0.4 * moved));
  CHECK(c.retained_after_percent.front() > a.retained_after_percent.front());  // fines in the pan
}

TEST_CASE("a recorded run re-sieved under another fragment rule is the run simulated with it", "[fragments][variants][simulation][diagnosis]") {
  const ugm::test::MiniCrush mini = ugm::test::mini_crush("resieved_run", 2, 3);
  ugm::ModelParameters base;
  base.set("sigma_w_MPa", 200.0);
  ugm::ModelParameters split = base;
  split.fragments = "split";
  split.set("next_sieve_share", 0.4);
  const ugm::RunResult a = ugm::simulate(mini.experiment, base, mini.options);
  const ugm::RunResult c = ugm::simulate(mini.experiment, split, mini.options);
  REQUIRE(a.n_fractured > 0);
  const ugm::RunResult resieved = ugm::resieved(mini.experiment, a, split);
  REQUIRE(resieved.retained_after_percent.size() == c.retained_after_percent.size());
  for (std::size_t k = 0; k < c.retained_after_percent.size(); ++k)
    CHECK(resieved.retained_after_percent[k] == Approx(c.retained_after_percent[k]).margin(1e-9));
  CHECK(resieved.bg_percent == Approx(c.bg_percent).margin(1e-9));
  CHECK(resieved.parameters.fragments == "split");
  CHECK(resieved.parameters.value("next_sieve_share") == 0.4);
  // And back: the split run re-sieved by the base rule is the base run's analysis.
  const ugm::RunResult back = ugm::resieved(mini.experiment, c, base);
  for (std::size_t k = 0; k < a.retained_after_percent.size(); ++k)
    CHECK(back.retained_after_percent[k] == Approx(a.retained_after_percent[k]).margin(1e-9));

  // A record its own rule does not reproduce (here: an after-test analysis changed) is refused.
  ugm::RunResult tampered = a;
  tampered.retained_after_percent.back() += 0.5;
  CHECK_THROWS_WITH(ugm::resieved(mini.experiment, tampered, split), Catch::Contains("cannot be re-sieved") && Catch::Contains("packing seed"));
}
