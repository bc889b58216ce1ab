#pragma once
// Variant `weakening size-dependent` (issue 15): the stiffness left after fracture depends on the
// particle's size, Cw(d) = cw (d / 13 mm)^beta. The paper suspects that smaller aggregates fragment,
// and so soften, differently; beta < 0 leaves small particles stiffer after fracture, beta > 0
// softer. 13 mm is the paper's single size, so cw keeps its meaning there.
// Decision: Cw(d) is capped at 1 (a fracture never stiffens a particle).
// beta = 0 is the base model bit for bit: pow(x, 0) is exactly 1 and min(1, cw) is cw.

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/weakening.hpp"

namespace ugm {

class SizeDependentWeakening final : public Weakening {
 public:
  static constexpr const char* registry_name = "size-dependent";
  static constexpr double reference_diameter_m = 13e-3;

  SizeDependentWeakening(double cw, double beta) : cw_(cw), beta_(beta) {
    if (!(cw > 0.0 && cw <= 1.0) || !std::isfinite(beta))
      throw std::invalid_argument("size-dependent weakening: expected 0 < cw <= 1 and a finite beta, got cw " + std::to_string(cw) +
                                  ", beta " + std::to_string(beta));
  }
  std::string name() const override { return registry_name; }
  ParameterSet parameters() const override { return {{"cw", cw_}, {"beta", beta_}}; }
  double stiffness_share(double diameter_m) const {
    return std::min(1.0, cw_ * std::pow(diameter_m / reference_diameter_m, beta_));
  }
  WeakeningOutcome after_fracture(const FractureState& state) const override {
    return {stiffness_share(state.diameter_m) * state.initial_modulus_Pa, false};
  }

 private:
  double cw_, beta_;
};

}  // namespace ugm
