#pragma once
// Contiguous shares of a loop's range, one a thread, sized by what each thread's share cost last
// time. With the particles in spatial order (spatial_order.hpp) a contiguous share is a region of
// the specimen, the same every step, so its data stay in one core's cache; equal shares are not
// equal work, though: in a loaded specimen the contacts and their laws crowd where the force is,
// and a static split of the dense_50kN run kept 28 % of the CPU time waiting at barriers. Each
// step the shares move so that, at the cost per iteration each thread measured, every thread
// would have taken as long; the move is damped by half, so timing noise does not make them swing.
//
// Results do not depend on it: each iteration is computed alone, and no sum runs over a share.
// A value type fed with times, so its shares are tested without a clock.

#include <utility>
#include <vector>

namespace ugm {

class RangeBalancer {
 public:
  // Makes the shares for up to `threads` threads ready (equal at first); call it before the
  // threads ask for theirs, so that share() only reads.
  void prepare(int threads);
  // Thread t's share [first, last) of [0, count) among `threads` (prepared).
  std::pair<long, long> share(int thread, int threads, long count) const;
  // The seconds each thread spent on its share of the last loop of `count`; moves the boundaries.
  void took(const std::vector<double>& seconds, long count);
  // The boundaries for `threads` threads, as fractions of the range: 0 = b0 < ... < bT = 1.
  const std::vector<double>& boundaries(int threads) const;

 private:
  // Per thread count (the tuner switches between one thread and the team): equal shares at first.
  std::vector<std::vector<double>> bounds_by_threads_;
};

}  // namespace ugm
