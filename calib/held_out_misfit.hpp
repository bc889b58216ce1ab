#pragma once
// How well a model predicts an experiment it was not fitted to (issue 16 item 3): the misfit of
// its K seeds against the measured repetitions, as a user reads it (curve rms, Bg, the sieves) and
// as the noise judges it (the signature's chi2 summed over its groups); and two models compared on
// the same seeds (common random numbers), the gain with a 95 % jackknife interval over the seeds.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calib/misfit_signature.hpp"

namespace ugm {

struct PredictionMisfit {
  double chi2 = 0.0;                 // the signature's group statistics summed ...
  int dof = 0;                       // ... and their degrees of freedom
  double curve_rms_percent = 0.0;    // rms over the objective's levels of (u_sim - u_meas) / u_meas
  double bg_error_points = 0.0;      // Bg simulated - measured (0 without a measured Bg)
  double sieves_rms_points = 0.0;    // rms over the compared classes of the change's error
  nlohmann::ordered_json to_json() const;
};
PredictionMisfit prediction_misfit(const MisfitSignature& signature);

struct HeldOutComparison {
  std::string experiment;
  std::vector<std::string> fitted_on;  // the experiments both models were fitted to
  PredictionMisfit before, after;      // the base model, the extended one
  double chi2_gain = 0.0;              // before.chi2 - after.chi2
  double gain_low = 0.0, gain_high = 0.0;  // its 95 % jackknife interval over the seeds (K >= 2)
  nlohmann::ordered_json to_json() const;
};

// read_before / read_after: the record as each model's instrument reads it; before / after: each
// model's runs on the same K seed pairs, in the same order. Both sides, and every jackknife subset,
// are measured with one yardstick: the repetitions' scatter and each model's seed scatter over all
// K in turn, the two chi2 averaged (a scatter re-estimated from K - 1 seeds would swamp the
// comparison; one model's alone would favour the one that scatters more). No parameter uncertainty
// enters on either side.
HeldOutComparison compare_held_out(const Experiment& read_before, const Experiment& read_after, const ObjectiveSpec& objective,
                                   const std::vector<RunResult>& before, const std::vector<RunResult>& after,
                                   const std::vector<std::string>& fitted_on);

}  // namespace ugm
