#pragma once
// The optimiser behind every fit, free of what is fitted: NLopt on the unit box [0, 1]^n (each
// coordinate a parameter between its bounds), an optional global stage on half the evaluations,
// then a local search from the best point seen. The fit, the paper's stages and the diagnosis's
// refits share it.

#include <functional>
#include <string>
#include <vector>

namespace ugm {

struct BoxSearchOptions {
  std::string algorithm = "bobyqa";           // local: bobyqa, sbplx, cobyla, neldermead
  bool global = false;                        // a global stage on half the evaluations first
  std::string global_algorithm = "direct-l";  // direct-l, crs2
  int max_evals = 40;
  double xtol_rel = 1e-3;
  void validate() const;                      // throws naming an unknown algorithm (--algorithm, --global-algorithm)
};

struct BoxSearchResult {
  std::vector<double> best_x;  // the start point when nothing beat it
  double best_value = 0.0;
  int evaluations = 0;         // calls of f (the start point's value is given, not counted)
  std::string stopped_early;   // why the search stopped before its tolerance or budget ("" when it did not)
};

// f(x, stage) with stage "global" or "local"; f_start is f at x_start, already known. A search
// that stops on round-off, or on NLopt's generic failure (BOBYQA gives up on a cancelling
// denominator, which seed noise in the objective can cause), keeps the best point found so far and
// says why in stopped_early.
BoxSearchResult minimise_in_unit_box(const std::function<double(const std::vector<double>&, const std::string&)>& f,
                                     const std::vector<double>& x_start, double f_start, const BoxSearchOptions& options);

}  // namespace ugm
