#pragma once
// What fracture does to a particle's stiffness (MODEL.md §6, eq. 17), and whether it may fracture
// again. The DEM particle keeps its size and mass.

#include <string>

#include "core/parameter_set.hpp"

namespace ugm {

struct FractureState {
  double initial_modulus_Pa;   // E before any fracture
  double current_modulus_Pa;   // E now
  int fractures_so_far;        // including the one being processed
  double diameter_m;
};

struct WeakeningOutcome {
  double modulus_Pa;           // E from the next force evaluation on
  bool may_fracture_again;
  // With may_fracture_again: the size its next strength is drawn for, as a share of its original
  // diameter (the failure law turns it into Weibull's size effect; the DEM sphere keeps its size).
  double fragment_size_ratio = 1.0;
};

class Weakening {
 public:
  virtual ~Weakening() = default;
  virtual std::string name() const = 0;
  virtual ParameterSet parameters() const = 0;
  virtual WeakeningOutcome after_fracture(const FractureState& state) const = 0;
  // The most fractures one particle may undergo: the simulation draws that many strength quantiles
  // per particle (the first as always, so a variant at 1 draws what the base model draws).
  virtual int max_fractures() const { return 1; }
};

// The base model: E <- Cw * E_initial, once; a particle fractures at most once.
class StiffnessReduction final : public Weakening {
 public:
  static constexpr const char* registry_name = "stiffness-reduction";
  explicit StiffnessReduction(double cw);
  std::string name() const override { return registry_name; }
  ParameterSet parameters() const override { return {{"cw", cw_}}; }
  WeakeningOutcome after_fracture(const FractureState& state) const override;
  double cw() const { return cw_; }

 private:
  double cw_;
};

}  // namespace ugm
