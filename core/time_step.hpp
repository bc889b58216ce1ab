#pragma once
// A stable explicit time step for the leapfrog: the lightest particle against its stiffest
// possible contact (a rigid wall: E_eff = E/(1-v^2), R0 = r).

#include "core/dem_system.hpp"

namespace ugm {

struct TimeStepChoice {
  double time_step_s;
  double critical_time_step_s;  // 2 sqrt(m_min / k_max): the single-contact stability limit
  double safety_factor;         // time_step / critical
  double stiffness_N_per_m;     // k_max used
  double lightest_mass_kg;
};

// k_max is the larger of the normal and tangential bounds at the contact's plastic onset force:
// the plastic branch caps the loading stiffness (eq. 10). Unloading from higher forces and several
// contacts acting at once stiffen a particle further; the safety factor (default 0.35, so
// omega dt stays below 2 for an effective stiffness of up to 8 k_max) covers both.
TimeStepChoice stable_time_step(const Particles& particles, const MaterialParameters& material,
                                double safety_factor = 0.35, double law_scale = 1.0);

}  // namespace ugm
