#pragma once
// Variant `fragments split` (issue 15): a share f of a fractured particle's volume goes to the next
// smaller sieve, as in the base model, and the rest spreads over the sieves below by halving: half
// of it one sieve further down, a quarter the next, and so on; the pan keeps what is left, so the
// volume is conserved. f < 1 makes fines, which show only in the after-test sieve masses: Bg
// (eq. 19) counts the volume that left its class wherever it went, so it does not see f. The DEM is
// untouched (the fragments are bookkeeping, MODEL.md §6). Decision: halving
// per sieve is the stated law for the rest. f = 1 is the base model bit for bit (nothing else is
// added).

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/fragment_model.hpp"

namespace ugm {

class SplitFragments final : public FragmentModel {
 public:
  static constexpr const char* registry_name = "split";

  explicit SplitFragments(double next_sieve_share) : share_(next_sieve_share) {
    if (!(share_ >= 0.0 && share_ <= 1.0))
      throw std::invalid_argument("split fragments: the share to the next smaller sieve must lie in [0, 1], got " + std::to_string(share_));
  }
  std::string name() const override { return registry_name; }
  ParameterSet parameters() const override { return {{"next_sieve_share", share_}}; }
  void add_fragments(const SieveSet&, std::size_t parent, double volume, SieveAnalysis& analysis) const override {
    if (parent <= 1 || share_ == 1.0) {  // from the finest sieve or the pan there is only the pan below
      analysis.class_volume_m3.at(parent == 0 ? 0 : parent - 1) += volume;
      return;
    }
    analysis.class_volume_m3.at(parent - 1) += share_ * volume;
    double rest = (1.0 - share_) * volume;
    for (std::size_t c = parent - 1; c-- > 1;) {
      analysis.class_volume_m3[c] += 0.5 * rest;
      rest -= 0.5 * rest;
    }
    analysis.class_volume_m3[0] += rest;
  }

 private:
  double share_;
};

}  // namespace ugm
