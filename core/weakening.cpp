#include "core/weakening.hpp"

#include <stdexcept>

namespace ugm {

StiffnessReduction::StiffnessReduction(double cw) : cw_(cw) {
  if (!(cw > 0.0 && cw <= 1.0))
    throw std::invalid_argument("stiffness-reduction: cw must lie in (0, 1], got " + std::to_string(cw));
}

WeakeningOutcome StiffnessReduction::after_fracture(const FractureState& state) const {
  return {cw_ * state.initial_modulus_Pa, false};  // eq. 17
}

}  // namespace ugm
