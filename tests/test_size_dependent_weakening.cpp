// Variant `weakening size-dependent`: Cw(d) = cw (d / 13 mm)^beta. At beta = 0 it is the base model
// bit for bit and shares its simulation key; off it, fractured small particles stay stiffer
// (beta < 0) and the specimen with them.

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "calib/calibration.hpp"
#include "calib/synthetic_lab.hpp"
#include "core/model_registry.hpp"
#include "io/simulation.hpp"
#include "core/size_dependent_weakening.hpp"
#include "tests/variant_checks.hpp"

namespace fs = std::filesystem;

TEST_CASE("size-dependent weakening: the base law at beta 0, Cw(d) = cw (d / 13 mm)^beta capped at 1 off it", "[weakening][variants]") {
  const ugm::StiffnessReduction base(0.3);
  const ugm::SizeDependentWeakening at_base(0.3, 0.0);
  for (double d : {2e-3, 5.6e-3, 10e-3, 13e-3, 16e-3}) {
    const ugm::FractureState state{45e9, 45e9, 1, d};
    CHECK(at_base.after_fracture(state).modulus_Pa == base.after_fracture(state).modulus_Pa);
  }
  const ugm::SizeDependentWeakening small_stiffer(0.3, -1.0);
  CHECK(small_stiffer.stiffness_share(13e-3) == Approx(0.3));
  CHECK(small_stiffer.stiffness_share(6.5e-3) == Approx(0.6));
  CHECK(small_stiffer.stiffness_share(1e-3) == 1.0);  // 0.3 * 13 capped
  CHECK_FALSE(small_stiffer.after_fracture({45e9, 45e9, 1, 6.5e-3}).may_fracture_again);
  const ugm::SizeDependentWeakening small_softer(0.3, 1.0);
  CHECK(small_softer.stiffness_share(6.5e-3) == Approx(0.15));

  const ugm::ModelRegistry& registry = ugm::builtin_model_registry();
  const auto built = registry.make_weakening("size-dependent", {});
  CHECK(built->parameters().at("beta") == 0.0);
  CHECK(built->parameters().at("cw") == 0.3);
  CHECK_THROWS_WITH(registry.make_weakening("size-dependent", {{"beta", 9.0}}), Catch::Contains("beta = 9"));
}

TEST_CASE("size-dependent weakening in the model: beta needs the variant, beta 0 keys as the base model", "[weakening][variants][parameters]") {
  ugm::ModelParameters stray;
  stray.set("beta", -0.5);
  CHECK_THROWS_WITH(stray.validate(), Catch::Contains("beta") && Catch::Contains("weakening size-dependent"));

  const ugm::Experiment experiment = ugm::load_experiment((fs::path(UGM_TEST_SOURCE_DIR) / "experiments" / "mini_crush").string());
  const ugm::RunOptions options;
  ugm::ModelParameters base, variant;
  variant.weakening = "size-dependent";
  CHECK_NOTHROW(variant.validate());
  CHECK(ugm::simulation_key(experiment, variant, options) == ugm::simulation_key(experiment, base, options));
  CHECK(parameters_json(variant).dump().find("beta") == std::string::npos);  // at its default it is not written
  variant.set("beta", -0.5);
  CHECK(ugm::simulation_key(experiment, variant, options) != ugm::simulation_key(experiment, base, options));
  CHECK(parameters_json(variant)["beta"] == -0.5);
  const ugm::ModelParameters back = ugm::parameters_from_json(parameters_json(variant), "test");
  CHECK(back.weakening == "size-dependent");
  CHECK(back.value("beta") == -0.5);
}

TEST_CASE("size-dependent weakening on a crushing mini experiment: bit-identical at beta 0, stiffer with beta < 0", "[weakening][variants][simulation]") {
  const ugm::test::MiniCrush mini = ugm::test::mini_crush("size_dependent", 2, 3);
  ugm::ModelParameters base;
  base.set("sigma_w_MPa", 150.0);  // many fractures among the 10 mm spheres
  ugm::ModelParameters at_base = base;
  at_base.weakening = "size-dependent";
  const ugm::RunResult a = ugm::test::check_nests_base_model(mini, base, at_base);
  REQUIRE(a.n_fractured > 5);

  // (10 mm / 13 mm)^-3 = 2.2: the fractured 10 mm spheres keep 0.66 of E instead of 0.3.
  ugm::ModelParameters stiffer = at_base;
  stiffer.set("beta", -3.0);
  const ugm::RunResult c = ugm::simulate(mini.experiment, stiffer, mini.options);
  INFO("compression at Pmax: base " << a.compression.compression_at_peak_m << " m, beta -3 " << c.compression.compression_at_peak_m << " m");
  CHECK(c.compression.compression_at_peak_m < a.compression.compression_at_peak_m);
}

// The recovery the discrepancy analysis relies on: a beta planted in synthetic data is found by a
// fit that is not told it. On equal spheres beta only rescales cw; a graded mini (5.6-16 mm, about
// 170 spheres) fractures particles of several sizes, so beta bends the curve in its own way.
// Measured at 4 seeds: -2.13 +- 0.98 for a planted -2 (95 s on 2 busy cores).
TEST_CASE("a fit of beta alone recovers a beta planted in graded mini data", "[fit][slow][variants]") {
  const fs::path dir = ugm::test::scratch("fit_beta_recovery");
  ugm::SynthSpec truth = ugm::default_synth_spec(4);
  truth.parameters.weakening = "size-dependent";
  truth.parameters.set("sigma_w_MPa", 150.0);  // Bg 10-17 %: particles of every size fracture
  truth.parameters.set("beta", -2.0);          // fractured 6 mm particles keep 1.0 of E, 16 mm ones 0.2
  truth.run.cache_dir = dir / "cache";
  ugm::synthesise(ugm::load_experiment((ugm::test::fixtures / "mini_graded").string()), truth, dir / "data");
  const ugm::Experiment data = ugm::load_experiment((dir / "data").string());

  ugm::FitSpec spec;
  spec.fit = {"beta"};  // start: the base model's 0
  spec.start.weakening = "size-dependent";
  spec.start.set("sigma_w_MPa", 150.0);
  spec.seeds = 4;  // seeds 1-4 against the data's 101-104: not the data's own specimens
  spec.max_evals = 16;
  spec.run.cache_dir = dir / "cache";
  const ugm::FitResult fit = ugm::run_fit(dir / "runs.sqlite", data, spec);
  const auto& beta = fit.json["parameters"]["beta"];
  INFO(beta.dump());
  REQUIRE(beta["identifiable"].get<bool>());
  CHECK(beta["ci95"][0].get<double>() <= -2.0);
  CHECK(beta["ci95"][1].get<double>() >= -2.0);
  CHECK(beta["value"].get<double>() < -1.0);  // found on the side it was planted, not left at the start
  // Curves and Bg both rest on the 4 repetitions against 4 seeds: with the simulated mean exact every
  // residual scale shrinks by sqrt(1/4) / sqrt(1/4 + 1/4), so the standard error by sqrt(2).
  CHECK(beta["stderr_unlimited_seeds"].get<double>() == Approx(beta["stderr"].get<double>() / std::sqrt(2.0)).epsilon(1e-9));
  CHECK(fit.json["parameters"]["weakening"] == "size-dependent");
}
