// MODEL.md §3: the normal law against hand-computed values, its continuity, and its unloading
// branch (which must dissipate, never create, energy).

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/contact_pair.hpp"
#include "core/normal_law.hpp"
#include "tests/test_materials.hpp"

using ugm::NormalHistory;
using ugm::NormalLaw;

namespace {

using ugm::test::granite;

NormalLaw particle_pair(double radius1_m, double radius2_m) {
  return NormalLaw(ugm::effective_radius(radius1_m, radius2_m), ugm::effective_modulus(granite, granite));
}
NormalLaw particle_wall(double radius_m) {
  return NormalLaw(ugm::effective_radius_against_wall(radius_m), ugm::effective_modulus_against_wall(granite));
}

// Reference values computed by hand (python, double precision) from eqs. 3-11 with E = 45 GPa,
// v = 0.15: E_eff = 45/(2 * 0.9775) GPa between particles and 45/0.9775 GPa against a wall.
struct HandValues {
  double kp, Fs, h1, hL, F_hL, slope, F_1e5, F_4e5, F_15e5, hp_15e5, F_unload_12e5;
};

void check_against(const NormalLaw& law, const HandValues& v) {
  CHECK(law.kp() == Approx(v.kp).epsilon(1e-9));
  CHECK(law.asperity_force_N() == Approx(v.Fs).epsilon(1e-9));
  CHECK(law.hertz_offset_m() == Approx(v.h1).epsilon(1e-8));
  CHECK(law.plastic_overlap_m() == Approx(v.hL).epsilon(1e-9));
  CHECK(law.plastic_onset_force_N() == Approx(v.F_hL).epsilon(1e-8));
  CHECK(law.plastic_slope_N_per_m() == Approx(v.slope).epsilon(1e-8));
  CHECK(law.loading_force(1e-5) == Approx(v.F_1e5).epsilon(1e-9));
  CHECK(law.loading_force(4e-5) == Approx(v.F_4e5).epsilon(1e-8));
  CHECK(law.loading_force(1.5e-4) == Approx(v.F_15e5).epsilon(1e-8));
  CHECK(law.permanent_overlap(1.5e-4) == Approx(v.hp_15e5).epsilon(1e-8));
  CHECK(law.evaluate(1.2e-4, NormalHistory{1.5e-4}).force_N == Approx(v.F_unload_12e5).epsilon(1e-8));
}

}  // namespace

TEST_CASE("normal law matches hand-computed values for two radius pairs and a wall", "[normal]") {
  SECTION("two 13 mm spheres: R0 = 3.25 mm") {
    check_against(particle_pair(6.5e-3, 6.5e-3),
                  {1749629808, 52, 1.040515162e-05, 6.16e-05, 640.8930482, 18778052.92, 26, 281.6892984,
                   2300.872927, 2.996783396e-05, 1494.66105});
  }
  SECTION("16 mm on 2 mm: R0 = 0.889 mm") {
    check_against(particle_pair(8e-3, 1e-3),
                  {915015029.2, 14.22222222, 1.377184391e-05, 3.137777778e-05, 67.59535089, 5759025.74,
                   7.111111111, 117.2509506, 750.743782, 6.235865963e-05, 400.4325144});
  }
  SECTION("13 mm sphere on a rigid wall: R0 = 6.5 mm") {
    check_against(particle_wall(6.5e-3),
                  {4948700408, 104, 1.238456379e-05, 0.0001032, 4282.828387, 70739544.39, 52, 718.1563817,
                   7593.439065, 1.696531069e-05, 5175.667419});
  }
}

TEST_CASE("normal law is continuous at hs and hL and slope-continuous at hL", "[normal]") {
  for (const NormalLaw& law : {particle_pair(6.5e-3, 6.5e-3), particle_pair(8e-3, 1e-3), particle_wall(4e-3)}) {
    const double hs = law.asperity_overlap_m(), hL = law.plastic_overlap_m();
    const double eps = 1e-13;  // m: far below any overlap of interest, far above rounding
    CHECK(law.loading_force(hs - eps) == Approx(law.loading_force(hs + eps)).epsilon(1e-6));
    CHECK(law.loading_force(hL - eps) == Approx(law.loading_force(hL + eps)).epsilon(1e-6));
    const double step = 1e-9;
    const double slope_below = (law.loading_force(hL) - law.loading_force(hL - step)) / step;
    const double slope_above = (law.loading_force(hL + step) - law.loading_force(hL)) / step;
    CHECK(slope_below == Approx(slope_above).epsilon(1e-4));
    CHECK(slope_above == Approx(law.plastic_slope_N_per_m()).epsilon(1e-4));
    // The asperity line meets the Hertz curve at hs with a kink, as the paper's law has.
    CHECK(law.loading_stiffness(hs + eps) > law.loading_stiffness(hs - eps));
  }
}

TEST_CASE("unloading from each regime follows the Hertzian branch through (h_max, F_max)", "[normal]") {
  const NormalLaw law = particle_pair(6.5e-3, 6.5e-3);
  const double hs = law.asperity_overlap_m(), hL = law.plastic_overlap_m();
  // Asperity regime but past the reversible limit, Hertz regime, plastic regime.
  for (double h_max : {0.9 * hs, 0.5 * (hs + hL), 3.0 * hL}) {
    const double f_max = law.loading_force(h_max);
    const double h_p = h_max - std::pow(f_max / law.kp(), 2.0 / 3.0);
    REQUIRE(h_p > 0.0);
    CHECK(law.permanent_overlap(h_max) == Approx(h_p).epsilon(1e-12));
    const NormalHistory history{h_max};
    CHECK(law.evaluate(h_max * (1 - 1e-12), history).force_N == Approx(f_max).epsilon(1e-6));
    for (double fraction : {0.99, 0.8, 0.5}) {
      const double h = h_p + fraction * (h_max - h_p);
      const auto response = law.evaluate(h, history);
      CHECK_FALSE(response.on_loading_curve);
      CHECK(response.force_N == Approx(law.kp() * std::pow(h - h_p, 1.5)).epsilon(1e-10));
      CHECK(response.force_N < law.loading_force(h));
      CHECK(response.history.max_overlap_m == h_max);
    }
    CHECK(law.evaluate(0.5 * h_p, history).force_N == 0.0);  // gap below the permanent overlap
  }
}

TEST_CASE("a tiny asperity contact is reversible and unloads along the loading line", "[normal]") {
  const NormalLaw law = particle_pair(6.5e-3, 6.5e-3);
  const double h_max = 1e-7;
  REQUIRE(law.permanent_overlap(h_max) <= 0.0);
  const auto response = law.evaluate(0.5 * h_max, NormalHistory{h_max});
  CHECK(response.on_loading_curve);
  CHECK(response.force_N == Approx(law.loading_force(0.5 * h_max)));
}

TEST_CASE("the unloading branch never lies above the loading curve", "[normal]") {
  for (const NormalLaw& law : {particle_pair(6.5e-3, 6.5e-3), particle_pair(8e-3, 1e-3), particle_wall(6.5e-3)}) {
    for (double h_max = 1e-7; h_max < 5e-4; h_max *= 1.3) {
      for (double fraction = 0.01; fraction < 1.0; fraction += 0.07) {
        const double h = fraction * h_max;
        INFO("h_max " << h_max << " h " << h);
        CHECK(law.evaluate(h, NormalHistory{h_max}).force_N <= law.loading_force(h) * (1 + 1e-12));
      }
    }
  }
}

namespace {
// Work done on the contact along a path of overlaps, trapezoidal, with the history carried along.
double work_along(const NormalLaw& law, const std::vector<double>& waypoints, NormalHistory& history) {
  double work = 0.0;
  constexpr int steps_per_leg = 20000;
  double h_prev = waypoints.front();
  double f_prev = law.evaluate(h_prev, history).force_N;
  for (std::size_t leg = 1; leg < waypoints.size(); ++leg) {
    for (int i = 1; i <= steps_per_leg; ++i) {
      const double h = waypoints[leg - 1] + (waypoints[leg] - waypoints[leg - 1]) * i / steps_per_leg;
      const auto response = law.evaluate(h, history);
      history = response.history;
      work += 0.5 * (f_prev + response.force_N) * (h - h_prev);
      h_prev = h;
      f_prev = response.force_N;
    }
  }
  return work;
}
}  // namespace

TEST_CASE("a load-unload-reload cycle dissipates energy and never creates it", "[normal][energy]") {
  const NormalLaw law = particle_pair(6.5e-3, 6.5e-3);
  const double hL = law.plastic_overlap_m();
  for (double h_max : {0.5 * hL, 2.0 * hL, 5.0 * hL}) {
    const double h_p = law.permanent_overlap(h_max);
    NormalHistory history{};
    const double loading_work = work_along(law, {0.0, h_max}, history);
    const double recovered = -work_along(law, {h_max, h_p}, history);
    const double dissipated = loading_work - recovered;
    INFO("h_max " << h_max << " loading work " << loading_work << " recovered " << recovered);
    CHECK(dissipated > 0.01 * loading_work);
    // Unload-reload along the branch is elastic: no net work within quadrature error.
    const double cycle = work_along(law, {h_p, h_max, 0.5 * (h_p + h_max), h_max}, history);
    CHECK(cycle == Approx(recovered).epsilon(1e-6));
    // Reloading past h_max rejoins the loading curve.
    CHECK(law.evaluate(1.1 * h_max, history).force_N == Approx(law.loading_force(1.1 * h_max)));
    // Closed form: recovered elastic energy of the Hertzian branch, (2/5) kp (h_max - h_p)^2.5.
    CHECK(recovered == Approx(0.4 * law.kp() * std::pow(h_max - h_p, 2.5)).epsilon(1e-6));
  }
}

TEST_CASE("an opened contact loses its history", "[normal]") {
  const NormalLaw law = particle_pair(6.5e-3, 6.5e-3);
  const auto response = law.evaluate(-1e-6, NormalHistory{1e-4});
  CHECK(response.force_N == 0.0);
  CHECK(response.history.max_overlap_m == 0.0);
}

TEST_CASE("softening the modulus takes effect on an unloading contact at once", "[normal]") {
  // F_max is derived from h_max with the current law, so after fracture (MODEL.md §6) the branch
  // is that of the weakened law, still below its loading curve.
  const NormalLaw intact = particle_pair(6.5e-3, 6.5e-3);
  const NormalLaw weakened(intact.effective_radius_m(), 0.3 * ugm::effective_modulus(granite, granite));
  const NormalHistory history{3.0 * intact.plastic_overlap_m()};
  const double h = 2.5 * intact.plastic_overlap_m();
  CHECK(weakened.evaluate(h, history).force_N < intact.evaluate(h, history).force_N);
  CHECK(weakened.evaluate(h, history).force_N <= weakened.loading_force(h));
}

TEST_CASE("the Mindlin factor handed to the tangential law is kp^(2/3) F^(1/3) on every branch", "[normal][tangential]") {
  const NormalLaw law = particle_pair(6.5e-3, 6.5e-3);
  const double hs = law.asperity_overlap_m(), hL = law.plastic_overlap_m();
  for (double h : {0.5 * hs, 0.5 * (hs + hL), 3.0 * hL}) {
    const auto loading = law.evaluate(h, NormalHistory{});
    CHECK(loading.mindlin_base == Approx(std::cbrt(law.kp() * law.kp() * loading.force_N)).epsilon(1e-12));
    const auto unloading = law.evaluate(0.9 * h, NormalHistory{h});
    if (unloading.force_N > 0.0)
      CHECK(unloading.mindlin_base == Approx(std::cbrt(law.kp() * law.kp() * unloading.force_N)).epsilon(1e-12));
  }
  CHECK(law.evaluate(-1e-6, NormalHistory{}).mindlin_base == 0.0);
}
