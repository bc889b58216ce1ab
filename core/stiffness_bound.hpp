#pragma once
// The stiffest a contact can get, which is what a stable explicit time step must resolve.

#include "core/normal_law.hpp"
#include "core/tangential_law.hpp"

namespace ugm {

struct ContactStiffnessBound {
  double normal_N_per_m;
  double tangential_N_per_m;
  double largest() const { return normal_N_per_m > tangential_N_per_m ? normal_N_per_m : tangential_N_per_m; }
};

// On first loading the tangent stiffness grows through the Hertz regime and is capped by the
// plastic branch (eq. 10): max(Fs/hs, 1.5 kp sqrt(hL - h1)). Two stiffnesses keep growing with
// force, though: the unloading branch from F_max has 1.5 kp^(2/3) F_max^(1/3) at its top, and the
// Mindlin tangential stiffness (eq. 13) has the same form. Both need a bound on the force a
// contact can carry (the caller knows it: a contact cannot carry much more than the head force).
ContactStiffnessBound max_contact_stiffness(const NormalLaw& normal, const TangentialLaw& tangential,
                                            double force_bound_N);

}  // namespace ugm
