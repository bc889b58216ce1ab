#pragma once
// The paper's staged identification (`ugmcalib fit --procedure paper`), automated:
//   1. E alone on the initial part of the curve, the preload to `initial_part_kN`, with breakage
//      switched off (the simulated tests stop at that force);
//   2. sigma_w and Cw on Bg and the curve above `initial_part_kN`, E fixed at stage 1's value;
//   3. the joint uncertainty of E, sigma_w and Cw on the full objective at the staged answer (the
//      stages' own intervals are conditional on the stages before);
//   4. m from the seed scatter of Bg: the standard deviation of Bg over the K seeds at each
//      candidate m, set against the measured spread of the repetitions.
// The result file is run_fit's, with `procedure`, `stages` and `m_from_seed_scatter` added. The m
// of the parameter set stays the one stages 1-3 used (sigma_w means something else at another m);
// the m study is reported beside it, with the interval the measured spread allows.

#include <filesystem>
#include <functional>
#include <vector>

#include <nlohmann/json.hpp>

#include "calib/calibration.hpp"

namespace ugm {

struct PaperProcedureSpec {
  FitSpec base;                  // seeds, algorithm, evaluations per stage, start, bounds, run options
  double initial_part_kN = 5.0;  // MODEL.md §10: Cw shapes the curve above about 5 kN, E below
  std::vector<double> m_candidates{2.0, 3.0, 3.87, 5.0, 7.0};
  // Throws std::invalid_argument before any simulation: an initial part outside (preload, Pmax),
  // fewer than two m candidates, or anything FitSpec::validate refuses.
  void validate(const Experiment& experiment) const;
};

// Where a measured seed-scatter of Bg puts m, by interpolating log(sd) linearly in m between the
// candidates. `below` / `above`: the measured spread lies outside what the candidates produce.
struct MFromScatter {
  double estimate = 0.0;
  bool below = false, above = false;
};
MFromScatter m_for_scatter(const std::vector<double>& m, const std::vector<double>& seed_sd_percent, double measured_sd_percent);

FitResult run_paper_procedure(const RunPlace& database, const Experiment& experiment, const PaperProcedureSpec& spec,
                              const std::function<void(const FitProgress&)>& progress = {});

}  // namespace ugm
