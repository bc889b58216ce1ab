#include "core/time_step.hpp"

#include <cmath>
#include <stdexcept>

#include "core/contact_pair.hpp"
#include "core/stiffness_bound.hpp"

namespace ugm {

TimeStepChoice stable_time_step(const Particles& p, const MaterialParameters& material, double safety_factor,
                                double law_scale) {
  if (p.size() == 0) throw std::invalid_argument("stable_time_step: no particles");
  if (!(safety_factor > 0.0 && safety_factor <= 1.0))
    throw std::invalid_argument("stable_time_step: safety factor must lie in (0, 1]");
  double worst_ratio = INFINITY, worst_k = 0.0, worst_m = 0.0;
  const TangentialLaw tangential(material.poisson_ratio, material.wall_friction);
  NormalLawConstants constants = material.normal_constants;
  constants.asperity_force_N *= law_scale;
  for (std::size_t i = 0; i < p.size(); ++i) {
    // Only the lightest few matter, but the modulus may differ per particle: check them all.
    const double e_eff = effective_modulus_against_wall({p.initial_modulus[i], material.poisson_ratio});
    const NormalLaw law(effective_radius_against_wall(p.radius[i]), law_scale * e_eff, constants);
    const double k = max_contact_stiffness(law, tangential, law.plastic_onset_force_N()).largest();
    const double ratio = p.mass[i] / k;
    if (ratio < worst_ratio) worst_ratio = ratio, worst_k = k, worst_m = p.mass[i];
  }
  const double critical = 2.0 * std::sqrt(worst_ratio);
  return {safety_factor * critical, critical, safety_factor, worst_k, worst_m};
}

}  // namespace ugm
