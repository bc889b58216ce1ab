#pragma once
// A spatial order of particles: along a Morton (Z-order) curve through cells about a diameter
// wide, so that particles close in space are close in memory. DemSystem keeps its particles in this
// order: a thread's contiguous share is then a region of the specimen, and most pairs it computes
// join two of its own particles, where an order such as a packing file's (random in space) has
// both threads touch every cache line of every array each step (issue 17: 2 threads ran at x1.03 of
// one on the peers' D packing in file order, x1.56 in this order with static scheduling).

#include <cstdint>
#include <vector>

#include "core/particles.hpp"

namespace ugm {

// Indices of `p` in spatial order (ties, particles in one cell, in index order): the same
// positions give the same order.
std::vector<std::uint32_t> spatial_order(const Particles& p);

// `p` with particle k of the result taken from particle order[k].
Particles gathered(const Particles& p, const std::vector<std::uint32_t>& order);

// The inverse of `gathered`: writes particle k of `from` to particle order[k] of `to` (of the same
// size).
void scatter_into(const Particles& from, const std::vector<std::uint32_t>& order, Particles& to);

}  // namespace ugm
