// MODEL.md §4: Mindlin stiffness, stick below the Coulomb limit, slide at it, the contact plane
// turning, and the Agnolin-Roux point: unloading at a fixed tangential displacement creates no
// elastic energy.

#include <catch2/catch.hpp>

#include <cmath>

#include "core/contact_pair.hpp"
#include "core/normal_law.hpp"
#include "core/tangential_law.hpp"
#include "tests/test_materials.hpp"

using Eigen::Vector3d;
using ugm::TangentialHistory;
using ugm::TangentialLaw;

namespace {
using ugm::test::granite;
using ugm::test::z_normal;
const ugm::NormalLaw pair_law(3.25e-3, ugm::effective_modulus(granite, granite));
}  // namespace

TEST_CASE("Mindlin stiffness follows eq. 13", "[tangential]") {
  const TangentialLaw law(0.15, 0.7);
  const double force = 500.0;
  const double expected =
      2.0 * (1 - 0.15) / (2 - 0.15) * 1.5 * std::pow(pair_law.kp(), 2.0 / 3.0) * std::pow(force, 1.0 / 3.0);
  CHECK(law.stiffness(pair_law.kp_two_thirds(), force) == Approx(expected).epsilon(1e-12));
  CHECK(law.stiffness(pair_law.kp_two_thirds(), 0.0) == 0.0);
}

TEST_CASE("the tangential force sticks below mu F_N and slides at it", "[tangential]") {
  const TangentialLaw law(0.15, 0.7);
  const double kp = pair_law.kp_two_thirds(), normal_force = 1000.0;
  const double ks = law.stiffness(kp, normal_force);
  SECTION("stick: elastic, opposing the displacement, exactly -ks * delta") {
    TangentialHistory history;
    const Vector3d step(1e-7, 0, 0);
    for (int i = 0; i < 10; ++i) {
      const auto response = law.update(history, z_normal, step, kp, normal_force);
      CHECK_FALSE(response.sliding);
      history = response.history;
    }
    CHECK(history.force_N.x() == Approx(-ks * 1e-6).epsilon(1e-12));
    CHECK(history.force_N.norm() < 0.7 * normal_force);
  }
  SECTION("slide: capped at mu F_N, along the stored direction") {
    TangentialHistory history;
    bool slid = false;
    for (int i = 0; i < 200; ++i) {
      const auto response = law.update(history, z_normal, Vector3d(0, 1e-6, 0), kp, normal_force);
      slid = slid || response.sliding;
      history = response.history;
      CHECK(history.force_N.norm() <= 0.7 * normal_force * (1 + 1e-12));
    }
    CHECK(slid);
    CHECK(history.force_N.norm() == Approx(0.7 * normal_force).epsilon(1e-12));
    CHECK(history.force_N.y() < 0.0);
  }
  SECTION("the normal component of the displacement does not load the spring") {
    const auto response = law.update({}, z_normal, Vector3d(0, 0, 1e-6), kp, normal_force);
    CHECK(response.history.force_N.norm() == 0.0);
  }
}

TEST_CASE("the stored force turns with the contact plane and keeps its magnitude", "[tangential]") {
  const TangentialLaw law(0.15, 0.7);
  TangentialHistory history{Vector3d(-100.0, 0, 0), law.stiffness(pair_law.kp_two_thirds(), 1000.0)};
  const Vector3d tilted = Vector3d(0.1, 0, 1).normalized();
  const auto response = law.update(history, tilted, Vector3d::Zero(), pair_law.kp_two_thirds(), 1000.0);
  CHECK(response.history.force_N.norm() == Approx(100.0).epsilon(1e-12));
  CHECK(std::abs(response.history.force_N.dot(tilted)) < 1e-9);
}

TEST_CASE("Agnolin-Roux: unloading at fixed tangential displacement creates no elastic energy",
          "[tangential][energy]") {
  const TangentialLaw law(0.15, 0.7);
  const double kp = pair_law.kp_two_thirds();
  const double loaded = 2000.0, unloaded = 300.0;
  // Shear at the loaded state, well inside the Coulomb limit.
  TangentialHistory history;
  history = law.update(history, z_normal, Vector3d(2e-6, 0, 0), kp, loaded).history;
  REQUIRE(history.force_N.norm() < 0.7 * unloaded);  // the cap stays out of the way
  const double energy_start = ugm::tangential_elastic_energy_J(history);
  REQUIRE(energy_start > 0.0);

  double energy_max = energy_start;
  constexpr int steps = 100;
  // Unload, then reload, with no tangential motion at all: no work enters the spring.
  for (int i = 1; i <= 2 * steps; ++i) {
    const double s = i <= steps ? double(i) / steps : double(2 * steps - i) / steps;
    const double normal_force = loaded + s * (unloaded - loaded);
    history = law.update(history, z_normal, Vector3d::Zero(), kp, normal_force).history;
    energy_max = std::max(energy_max, ugm::tangential_elastic_energy_J(history));
    if (i == steps) {
      // The spring keeps its displacement: Ft = ks(F_N) * delta, not the old force at a softer ks.
      CHECK(history.force_N.norm() == Approx(law.stiffness(kp, unloaded) * 2e-6).epsilon(1e-9));
    }
  }
  CHECK(energy_max <= energy_start * (1 + 1e-12));
  CHECK(ugm::tangential_elastic_energy_J(history) <= energy_start * (1 + 1e-12));

  // Without the rescaling the same path would raise the energy by ks_loaded/ks_unloaded: the
  // spurious energy the correction exists to remove.
  const double ratio = law.stiffness(kp, loaded) / law.stiffness(kp, unloaded);
  const TangentialHistory naive_unloaded{Vector3d(-law.stiffness(kp, loaded) * 2e-6, 0, 0),
                                         law.stiffness(kp, unloaded)};
  CHECK(ugm::tangential_elastic_energy_J(naive_unloaded) == Approx(energy_start * ratio).epsilon(1e-9));
  CHECK(ratio > 1.5);
}

TEST_CASE("a contact whose normal force vanishes carries no tangential force", "[tangential]") {
  const TangentialLaw law(0.15, 0.7);
  TangentialHistory history{Vector3d(-50.0, 0, 0), law.stiffness(pair_law.kp_two_thirds(), 1000.0)};
  const auto response = law.update(history, z_normal, Vector3d(1e-6, 0, 0), pair_law.kp_two_thirds(), 0.0);
  CHECK(response.history.force_N.norm() == 0.0);
}

TEST_CASE("bad tangential parameters are refused", "[tangential]") {
  CHECK_THROWS_WITH(TangentialLaw(0.6, 0.7), Catch::Contains("Poisson"));
  CHECK_THROWS_WITH(TangentialLaw(0.15, -0.1), Catch::Contains("friction"));
}
