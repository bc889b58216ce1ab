#pragma once
// Contact failure as a role of the model (MODEL.md §5): at which contact force a particle
// fractures. A law factorises a particle's critical force at a contact as
// F_C = strength_factor(u) * radius_factor(R0), so the hot loop keeps one number per particle (from
// its strength quantile u) and one per contact (from its R0) and multiplies; the comparison that
// decides a fracture is `reaches_critical_force`, the same for particle and wall contacts.

#include <string>

#include "core/parameter_set.hpp"

namespace ugm {

class FailureLaw {
 public:
  virtual ~FailureLaw() = default;
  virtual std::string name() const = 0;
  virtual ParameterSet parameters() const = 0;
  virtual double strength_factor(double quantile) const = 0;
  virtual double radius_factor(double effective_radius_m) const = 0;
  // How much stronger a fragment of `size_ratio` times the particle's size is (the law's size effect
  // on the failure stress); a particle that may fracture again draws its next strength for it.
  virtual double strength_scale_for_size(double size_ratio) const = 0;
};

inline double critical_force_N(double strength_factor, double radius_factor) { return strength_factor * radius_factor; }

// Under a softened law (law_scale < 1) the force is compared at its real size; failure is only
// ever enabled at the real law (scale 1), where this is F >= F_C.
inline bool reaches_critical_force(double normal_force_N, double strength_factor, double radius_factor, double law_scale) {
  return normal_force_N >= critical_force_N(strength_factor, radius_factor) * law_scale;
}

}  // namespace ugm
