#pragma once
// Variant `weakening repeated` (issue 15): a fractured particle may fracture again, up to n times.
// Each fracture weakens it again (E <- cw E, so cw^k E_initial after k) and moves its volume one
// more sieve down; its next strength is a fresh quantile of its own, drawn for a fragment of
// 1/sqrt(2) of its previous size (the sieve series' step), which Weibull's size effect makes
// stronger by (1/sqrt 2)^(-3/m). Decisions: the fragment step is the sieve series' (one class per
// fracture) and the DEM sphere keeps its size (MODEL.md §6). n = 1 is the base model bit for bit:
// the first fracture gives cw E_initial and no further one, and the simulation draws the same
// quantiles.

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/weakening.hpp"

namespace ugm {

class RepeatedWeakening final : public Weakening {
 public:
  static constexpr const char* registry_name = "repeated";
  static constexpr double fragment_step = M_SQRT1_2;

  RepeatedWeakening(double cw, double max_fractures) : cw_(cw), max_fractures_(static_cast<int>(max_fractures)) {
    if (!(cw > 0.0 && cw <= 1.0)) throw std::invalid_argument("repeated weakening: cw must lie in (0, 1], got " + std::to_string(cw));
    if (!(max_fractures >= 1.0 && max_fractures <= 10.0) || max_fractures != std::floor(max_fractures))
      throw std::invalid_argument("repeated weakening: max_fractures must be a whole number from 1 to 10, got " + std::to_string(max_fractures));
  }
  std::string name() const override { return registry_name; }
  ParameterSet parameters() const override { return {{"cw", cw_}, {"max_fractures", double(max_fractures_)}}; }
  int max_fractures() const override { return max_fractures_; }
  WeakeningOutcome after_fracture(const FractureState& state) const override {
    const bool again = state.fractures_so_far < max_fractures_;
    return {cw_ * state.current_modulus_Pa, again, std::pow(fragment_step, state.fractures_so_far)};
  }

 private:
  double cw_;
  int max_fractures_;
};

}  // namespace ugm
