// Contact failure as a role (core/failure_law.hpp): the one comparison that decides a fracture,
// the base law built by the registry, and the engine fracturing a particle at the step its
// contact force first reaches the critical force of eq. 15.

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/contact_pair.hpp"
#include "core/dem_system.hpp"
#include "core/model_registry.hpp"
#include "core/time_step.hpp"
#include "core/weakening.hpp"
#include "core/weibull_failure.hpp"

TEST_CASE("a force fails a particle from its critical force on, compared at its real size under a softened law", "[failure]") {
  const double strength = 2.0e9, radius_factor = 1.5e-6, critical = strength * radius_factor;
  CHECK(ugm::critical_force_N(strength, radius_factor) == critical);
  CHECK(ugm::reaches_critical_force(critical, strength, radius_factor, 1.0));
  CHECK_FALSE(ugm::reaches_critical_force(std::nextafter(critical, 0.0), strength, radius_factor, 1.0));
  // A law softened to 1e-3 carries 1e-3 of the real force at the same overlap.
  CHECK(ugm::reaches_critical_force(1e-3 * critical * 1.000001, strength, radius_factor, 1e-3));
  CHECK_FALSE(ugm::reaches_critical_force(1e-3 * critical * 0.999999, strength, radius_factor, 1e-3));
}

TEST_CASE("the registry's base failure law is Weibull's, with the paper's sigma_w and m by default", "[failure][registry]") {
  const ugm::ModelRegistry registry = ugm::builtin_model_registry();
  REQUIRE_FALSE(registry.failure_laws().empty());
  CHECK(registry.failure_laws().front().name == "weibull");
  const auto law = registry.make_failure_law("weibull", {{"sigma_w_MPa", 250.0}, {"m", 3.0}});
  const ugm::WeibullFailure direct({250e6, 3.0});
  CHECK(law->name() == "weibull");
  CHECK(law->parameters().at("sigma_w_MPa") == Approx(250.0));
  CHECK(law->parameters().at("m") == 3.0);
  for (double u : {0.1, 0.5, 0.9})
    for (double r0 : {1e-3, 3.25e-3, 6.5e-3})
      CHECK(ugm::critical_force_N(law->strength_factor(u), law->radius_factor(r0)) ==
            Approx(direct.critical_force_N(u, r0)).epsilon(1e-12));
  const auto paper = registry.make_failure_law("weibull", {});
  CHECK(paper->parameters().at("sigma_w_MPa") == Approx(300.0));
  CHECK(paper->parameters().at("m") == 3.87);
  CHECK_THROWS_WITH(registry.make_failure_law("weibull", {{"sigma_w", 300.0}}), Catch::Contains("'sigma_w'"));
  CHECK_THROWS_WITH(registry.make_failure_law("no-such-law", {}), Catch::Contains("known: weibull"));
}

TEST_CASE("two spheres in a head-on collision: the weaker fractures at the first step its contact force reaches F_C", "[failure][dem]") {
  const double r = 6.5e-3, v = 10.0;
  ugm::Particles p;
  const double mass = 2650.0 * 4.0 / 3.0 * M_PI * r * r * r;
  p.add(0.0, 0.0, 0.1, r, mass, 45e9);
  p.add(2 * r + 1e-6, 0.0, 0.1, r, mass, 45e9);
  p.vx[0] = v, p.vx[1] = -v;
  ugm::MaterialParameters material;
  material.local_damping = 0.0;
  material.gravity_m_per_s2 = 0.0;
  ugm::DemSystem system(p, material, ugm::Mould{0.05, 1e9, 0.0, false}, 1e-3);
  const ugm::WeibullFailure failure({300e6, 3.87});
  const ugm::StiffnessReduction weakening(0.3);
  const std::vector<double> quantiles = {0.05, 0.95};  // particle 0 is the weaker
  system.enable_failure(failure, weakening, quantiles);
  const double r0 = ugm::effective_radius(r, r);
  const double weaker_critical = failure.critical_force_N(quantiles[0], r0);

  const double dt = 0.05 * ugm::stable_time_step(system.particles(), material).time_step_s;
  double force_before = 0.0;
  for (int s = 0; s < 100000 && system.fractures().empty(); ++s) {
    const auto forces = system.pair_forces();
    force_before = forces.empty() ? 0.0 : forces.front().normal_force_N;
    system.step(dt);
  }
  REQUIRE(system.fractures().size() == 1);
  const ugm::FractureEvent& event = system.fractures().front();
  CHECK(event.particle == 0);
  CHECK(event.partner == 1);
  CHECK(event.contact == ugm::ContactKind::particle);
  CHECK(event.critical_force_N == Approx(weaker_critical).epsilon(1e-12));
  CHECK(event.normal_force_N >= event.critical_force_N);
  CHECK(force_before < event.critical_force_N);
  // The stronger one's F_C lies well above: it did not break.
  CHECK(failure.critical_force_N(quantiles[1], r0) > 2.0 * event.normal_force_N);
  CHECK(system.particles().fractured[0] == 1);
  CHECK(system.particles().fractured[1] == 0);
}
