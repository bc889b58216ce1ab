// The stiffness bound a stable time step is built on: no branch of the contact law may exceed it
// at forces up to the bound.

#include <catch2/catch.hpp>

#include <cmath>

#include "core/contact_pair.hpp"
#include "core/stiffness_bound.hpp"

TEST_CASE("no loading, unloading or tangential stiffness exceeds the bound", "[stiffness]") {
  const ugm::ElasticSolid granite{45e9, 0.15};
  const ugm::TangentialLaw tangential(0.15, 0.7);
  for (const ugm::NormalLaw& law :
       {ugm::NormalLaw(3.25e-3, ugm::effective_modulus(granite, granite)),
        ugm::NormalLaw(0.9e-3, ugm::effective_modulus(granite, granite)),
        ugm::NormalLaw(6.5e-3, ugm::effective_modulus_against_wall(granite))}) {
    const double force_bound = 20e3;
    const auto bound = ugm::max_contact_stiffness(law, tangential, force_bound);
    double largest_seen = 0.0;
    for (double h = 1e-8; law.loading_force(h) <= force_bound; h *= 1.01) {
      CHECK(law.loading_stiffness(h) <= bound.normal_N_per_m);
      // Unloading from h: the branch is stiffest at its top.
      const auto top = law.evaluate(h * (1 - 1e-9), ugm::NormalHistory{h});
      CHECK(top.stiffness_N_per_m <= bound.normal_N_per_m * (1 + 1e-9));
      CHECK(tangential.stiffness(law.kp_two_thirds(), law.loading_force(h)) <= bound.tangential_N_per_m * (1 + 1e-12));
      largest_seen = std::max(largest_seen, top.stiffness_N_per_m);
    }
    // The bound is reached, not just safe: within 1 % of the stiffest branch found.
    CHECK(largest_seen >= 0.99 * bound.normal_N_per_m);
  }
}

TEST_CASE("below the plastic onset force the loading branches set the bound", "[stiffness]") {
  const ugm::ElasticSolid granite{45e9, 0.15};
  const ugm::NormalLaw law(3.25e-3, ugm::effective_modulus(granite, granite));
  const auto bound = ugm::max_contact_stiffness(law, ugm::TangentialLaw(0.15, 0.7), 0.5 * law.plastic_onset_force_N());
  CHECK(bound.normal_N_per_m == Approx(law.plastic_slope_N_per_m()));
}
