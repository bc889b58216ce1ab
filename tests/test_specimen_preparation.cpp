// Specimen preparation (issue 14): layers, the levelling plate, the hand-over criterion, and the
// measures of specimen scatter (the paper's deviation from the mean curve, packing descriptors).

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <vector>

#include "calib/curve_scatter.hpp"
#include "calib/seed_scatter.hpp"
#include "io/experiment.hpp"
#include "core/packing_descriptors.hpp"
#include "io/packing_store.hpp"
#include "io/simulation.hpp"
#include "core/specimen.hpp"
#include "core/strike_off.hpp"

namespace fs = std::filesystem;

namespace {

ugm::LoadingCurve parabola(double stiffness_N_per_m2, double end_m) {
  ugm::LoadingCurve c;
  for (int k = 0; k <= 400; ++k) {
    const double u = end_m * k / 400.0;
    c.compression_m.push_back(u), c.force_N.push_back(stiffness_N_per_m2 * u * u);
  }
  return c;
}

// Mini specimen: about 100 equal 10 mm spheres in a 50 mm mould (tests/experiments/mini_equal).
ugm::SpecimenSpec mini_spec(const ugm::PreparationSpec& preparation) {
  ugm::SpecimenSpec spec;
  spec.sizes = ugm::EqualSpheres{10e-3};
  spec.solid_mass_kg = 0.139;
  spec.mould_radius_m = 0.025;
  spec.target_porosity = 0.5;
  spec.packing_seed = 2;
  spec.preparation = preparation;
  return spec;
}

}  // namespace

TEST_CASE("curves k u^2 with k 0.8, 1 and 1.2 deviate from their mean by 20 %", "[scatter]") {
  // Their mean is u^2; each is a fixed multiple of it, so the deviation is 20 % at every u.
  const double pmax = 35e3;
  const std::vector<ugm::LoadingCurve> curves = {parabola(0.8e9, 6e-3), parabola(1.0e9, 6e-3), parabola(1.2e9, 5e-3)};
  const auto d = ugm::largest_deviation_from_mean(curves, pmax);
  REQUIRE(d);
  CHECK(*d == Approx(0.2).epsilon(1e-9));
  // Four curves give four triples; a curve below 20 % of Pmax everywhere leaves nothing to measure.
  const auto triples = ugm::deviation_over_triples({curves[0], curves[1], curves[2], parabola(1.0e9, 6e-3)}, pmax);
  REQUIRE(triples);
  CHECK(triples->triples == 4);
  CHECK(triples->max == Approx(0.2).epsilon(1e-9));
  CHECK(triples->min < triples->max);
  CHECK_FALSE(ugm::largest_deviation_from_mean({parabola(1e6, 1e-3), parabola(1e6, 1e-3)}, pmax));
}

TEST_CASE("a descriptor's correlation with an outcome over seeds: Pearson's, none where a side does not vary", "[scatter]") {
  const std::vector<double> u{1.0, 2.0, 3.0, 4.0};
  CHECK(*ugm::correlation_over_seeds(u, {3.0, 5.0, 7.0, 9.0}) == Approx(1.0));
  CHECK(*ugm::correlation_over_seeds(u, {4.0, 3.0, 2.0, 1.0}) == Approx(-1.0));
  // (1,2,3,4) against (1,3,2,4): covariance 1, variances 1.25 each, r = 0.8
  CHECK(*ugm::correlation_over_seeds(u, {1.0, 3.0, 2.0, 4.0}) == Approx(0.8));
  // one packing read over four strength seeds: its porosity differs in the last bits only
  const double phi = 0.4401234567;
  const std::vector<double> same_packing{phi, std::nextafter(phi, 1.0), phi, std::nextafter(phi, 0.0)};
  CHECK_FALSE(ugm::correlation_over_seeds(same_packing, u).has_value());
  CHECK_FALSE(ugm::correlation_over_seeds(u, {2.0, 2.0, 2.0, 2.0}).has_value());
  CHECK_FALSE(ugm::correlation_over_seeds({1.0, 2.0}, {1.0, 2.0}).has_value());  // two seeds say nothing
  CHECK_FALSE(ugm::correlation_over_seeds(u, {1.0, 2.0, 3.0}).has_value());
}

TEST_CASE("a sphere resting on a square layer stands out by its height above the layer", "[scatter][packing]") {
  // A 4 x 4 square layer of touching 10 mm spheres (overlap 1 um), and one on top in the hollow
  // between four of them: its centre is r sqrt(2) above theirs.
  ugm::Packing p;
  const double r = 5e-3, pitch = 2 * r - 1e-6;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) p.x_m.push_back((i - 1.5) * pitch), p.y_m.push_back((j - 1.5) * pitch), p.z_m.push_back(r), p.radius_m.push_back(r);
  const double lift = std::sqrt(2.0) * r - 1e-6;
  p.x_m.push_back(0.0), p.y_m.push_back(0.0), p.z_m.push_back(r + lift), p.radius_m.push_back(r);
  const ugm::PackingDescriptors d = ugm::describe_packing(p);
  CHECK(d.median_surface_m == Approx(2 * r));
  CHECK(d.top_protrusion_m == Approx(lift));
  // 24 contacts in the layer, 4 under the top sphere: 2 x 28 / 17 per particle.
  CHECK(d.coordination_number == Approx(56.0 / 17.0));
}

TEST_CASE("a legacy preparation keeps its packing key, and a layered one has its own", "[packing]") {
  const ugm::SpecimenSpec legacy = mini_spec(ugm::PreparationSpec::legacy());
  CHECK_FALSE(ugm::specimen_spec_json(legacy).contains("preparation"));
  CHECK(ugm::specimen_spec_json(legacy)["generator"] == "packing-v2");
  ugm::PreparationSpec layered;
  layered.layers = 3;
  const ugm::SpecimenSpec spec = mini_spec(layered);
  CHECK(ugm::specimen_spec_json(spec)["generator"] == "packing-v3");
  CHECK(ugm::packing_key(spec) != ugm::packing_key(legacy));
  CHECK(ugm::preparation_from_json(ugm::preparation_json(layered), "here").layers == 3);
  CHECK_THROWS_WITH(ugm::preparation_from_json({{"layer", 3}}, "run 7"), Catch::Contains("run 7: unknown") && Catch::Contains("'layer'"));
  layered.layers = 0;
  CHECK_THROWS_WITH(layered.validate(), Catch::Contains("layers 0"));
}

TEST_CASE("the stiffening's sub-stages and the settling drag enter a packing key only away from their defaults", "[packing]") {
  // packing-v3's preparation (decades, no drag) keeps the key its packings and runs were recorded under.
  const ugm::PreparationSpec laboratory = ugm::PreparationSpec::laboratory_in_decades();
  const nlohmann::ordered_json at_default = ugm::preparation_json(laboratory);
  CHECK_FALSE(at_default.contains("stiffening_substages"));
  CHECK_FALSE(at_default.contains("stiffening_steps"));
  CHECK_FALSE(at_default.contains("settling_drag_per_s"));
  CHECK(ugm::generator_version_of(laboratory) == std::string("packing-v3"));
  // Today's default (packing-v4) is the same stiffened in sub-stages: its own version and key.
  const ugm::PreparationSpec substaged = ugm::PreparationSpec::laboratory();
  CHECK(ugm::generator_version_of(substaged) == std::string("packing-v4"));
  CHECK(ugm::generator_version_of(ugm::RunOptions{}.preparation) == std::string("packing-v4"));
  CHECK(ugm::preparation_json(substaged)["stiffening_substages"] == 10);
  CHECK(ugm::preparation_json(substaged)["stiffening_steps"] == 500);
  CHECK(ugm::packing_key(mini_spec(substaged)) != ugm::packing_key(mini_spec(laboratory)));
  ugm::PreparationSpec gentle = laboratory;
  gentle.stiffening_substages = 10;
  gentle.settling_drag_per_s = 200.0;
  CHECK(ugm::packing_key(mini_spec(gentle)) != ugm::packing_key(mini_spec(laboratory)));
  const ugm::PreparationSpec back = ugm::preparation_from_json(ugm::preparation_json(gentle), "here");
  CHECK(back.stiffening_substages == 10);
  CHECK(back.settling_drag_per_s == 200.0);
  CHECK_THROWS_WITH(ugm::preparation_from_json({{"stiffening_substages", 2.5}}, "run 3"), Catch::Contains("'stiffening_substages'"));
  gentle.stiffening_substages = 0;
  CHECK_THROWS_WITH(gentle.validate(), Catch::Contains("stiffening_substages 0"));
  gentle.stiffening_substages = 10;
  gentle.settling_drag_per_s = -1.0;
  CHECK_THROWS_WITH(gentle.validate(), Catch::Contains("settling_drag_per_s -1"));
}

TEST_CASE("a layered specimen levelled under a plate meets its porosity to the plate and is settled at hand-over", "[simulation][packing]") {
  ugm::PreparationSpec preparation;
  preparation.layers = 3;
  preparation.levelling_plate_N = 5.0;
  preparation.handover_rms_speed_m_per_s = 1e-4;
  const ugm::SpecimenSpec spec = mini_spec(preparation);
  const ugm::Packing p = ugm::prepare_packing(spec);
  CHECK(p.generator_version == "packing-v3");
  CHECK(std::abs(p.porosity - spec.target_porosity) <= spec.preparation.porosity_tolerance);
  // Settled below the criterion or until the RMS speed stops falling (a few rattlers): in any case
  // well below what the same specimen is handed over at without the settling.
  ugm::PreparationSpec unsettled = preparation;
  unsettled.handover_rms_speed_m_per_s = 0.0;
  const double unsettled_speed = ugm::prepare_packing(mini_spec(unsettled)).handover_rms_speed_m_per_s;
  INFO("handed over at " << p.handover_rms_speed_m_per_s << " m/s settled, " << unsettled_speed << " m/s not");
  CHECK((p.handover_rms_speed_m_per_s < 1e-4 || p.handover_rms_speed_m_per_s < 0.5 * unsettled_speed));
  double highest = 0.0;
  for (std::size_t i = 0; i < p.radius_m.size(); ++i) {
    highest = std::max(highest, p.z_m[i] + p.radius_m[i]);
    CHECK(std::hypot(p.x_m[i], p.y_m[i]) + p.radius_m[i] < spec.mould_radius_m + 1e-4);
    CHECK(p.z_m[i] - p.radius_m[i] > -1e-4);
  }
  // The surface is the plate's underside: it rests on the highest spheres (overlap of a few um
  // under 5 N), so no sphere stands above it and the highest top is where it is.
  CHECK(p.top_m <= highest);
  CHECK(highest - p.top_m < 20e-6);
  // Handed over in contact, not sprung apart by the stiffening (in this narrow mould most
  // contacts are with the walls, which are not counted).
  CHECK(ugm::describe_packing(p).coordination_number > 2.0);
}

TEST_CASE("the levelling plate's surface agrees with the head at the preload", "[simulation][packing]") {
  // MODEL.md §7: a deposition that targets porosity needs a surface before the head comes, one that
  // agrees with the head at the preload. The head's porosity is the laboratory's measure.
  ugm::RunOptions options;
  options.cache_dir = fs::temp_directory_path() / "ugm_test_cache_plate_surface";
  fs::remove_all(options.cache_dir);
  options.packing_seed = 2;  // the default preparation: laboratory-like, its plate at 2.5 kPa
  const ugm::Experiment experiment = ugm::load_experiment((fs::path(UGM_TEST_SOURCE_DIR) / "experiments" / "mini_equal").string());
  const ugm::RunResult r = ugm::simulate(experiment, {}, options);
  INFO("porosity to the plate " << r.porosity << ", to the head at the preload " << r.porosity_at_preload);
  CHECK(std::abs(r.porosity_at_preload - r.porosity) < 0.01);
  CHECK(r.compression.head_contacts_at_preload >= 1);
}

TEST_CASE("strike-off moves a proud sphere into the lowest hollow, onto the spheres there, and nothing else", "[packing]") {
  // Simple cubic stacking of 10 mm spheres, two layers, except in the column [0, 25) x [0, 25) mm,
  // which holds the bottom layer only; one sphere sits on a top-layer sphere at (-15, -15) mm.
  const double d = 10e-3, r = d / 2.0, gap = 0.2e-3, mould_radius = 50e-3;
  std::vector<double> x, y, z, diameters;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j) {
      const double px = (10.0 * i + 5.0) * 1e-3, py = (10.0 * j + 5.0) * 1e-3;
      if (std::hypot(px, py) > mould_radius - r) continue;
      for (int layer = 0; layer < 2; ++layer) {
        if (layer == 1 && px >= 0.0 && px < 25e-3 && py >= 0.0 && py < 25e-3) continue;
        x.push_back(px), y.push_back(py), z.push_back(r + layer * d), diameters.push_back(d);
      }
    }
  const std::size_t proud = x.size();
  x.push_back(-15e-3), y.push_back(-15e-3), z.push_back(r + 2 * d), diameters.push_back(d);
  const std::vector<double> x0 = x, y0 = y, z0 = z;

  CHECK(ugm::strike_off(x, y, z, diameters, mould_radius, 0.25 * d, gap) == 1);
  // To the column's centre (12.5, 12.5) mm, resting on the bottom sphere at (15, 15) mm, the nearest:
  // z = r + sqrt((d + gap)^2 - 2 (2.5 mm)^2).
  CHECK(x[proud] == Approx(12.5e-3));
  CHECK(y[proud] == Approx(12.5e-3));
  CHECK(z[proud] == Approx(r + std::sqrt((d + gap) * (d + gap) - 2.0 * 2.5e-3 * 2.5e-3)).epsilon(1e-12));
  for (std::size_t i = 0; i < proud; ++i) {
    INFO("sphere " << i);
    CHECK((x[i] == x0[i] && y[i] == y0[i] && z[i] == z0[i]));
    const double distance = std::sqrt((x[i] - x[proud]) * (x[i] - x[proud]) + (y[i] - y[proud]) * (y[i] - y[proud]) +
                                      (z[i] - z[proud]) * (z[i] - z[proud]));
    CHECK(distance >= d + gap - 1e-12);
  }
  // Level now: nothing stands proud, nothing moves.
  CHECK(ugm::strike_off(x, y, z, diameters, mould_radius, 0.25 * d, gap) == 0);
  // A threshold above the protrusion (10 mm) leaves the sphere where it was.
  std::vector<double> x1 = x0, y1 = y0, z1 = z0;
  CHECK(ugm::strike_off(x1, y1, z1, diameters, mould_radius, 1.01 * d, gap) == 0);
  CHECK(z1[proud] == z0[proud]);
}
