#pragma once
// Candidate pairs within a cutoff, found through a uniform cell grid: O(N) for bounded density.

#include <cstdint>
#include <utility>
#include <vector>

#include "core/particles.hpp"

namespace ugm {

struct CandidatePair {
  std::uint32_t i, j;  // i < j
};

// All pairs with centre distance < r_i + r_j + skin, sorted by (i, j) so that the order, and hence
// every sum over it, does not depend on the grid or the thread count.
std::vector<CandidatePair> find_candidate_pairs(const Particles& particles, double skin_m);

}  // namespace ugm
