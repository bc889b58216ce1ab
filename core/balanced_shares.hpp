#pragma once
// One OpenMP team over a loop's range, each thread on its RangeBalancer share, each share timed
// so that the balancer moves the boundaries for the next call. The step's three loops (pairs,
// particles, integration) all run this way; the bookkeeping lives here once.
//
// Each thread's body returns a value (whether a contact breaks, the largest drift) and the values
// are combined after the team in thread order. The combinations used (|, max) are exact, so the
// result does not depend on how the range was cut.

#include <omp.h>

#include <cstddef>
#include <vector>

#include "core/range_balancer.hpp"

namespace ugm {

// A loop whose range is cut by its own balancer; it keeps its scratch (each thread's seconds and
// result) between steps, so that a step of a small specimen allocates nothing.
template <class Result>
class BalancedLoop {
 public:
  // Runs body(first, last) -> Result on each thread's share of [0, count) with `threads` threads
  // and returns combine() of the results, starting from `identity`. The balancer learns from the
  // shares' times only when the team had the threads asked for (OpenMP may give fewer).
  template <class Combine, class Body>
  Result run(int threads, long count, Result identity, Combine combine, Body body) {
    // One thread has nothing to balance: the whole range, with no team and no clock. Each seed of
    // a study runs so, and the team's start and the two clock reads were about a third of a
    // 100-sphere step (README, "A run of one thread"). The same body over the same range: the same result.
    if (threads == 1) return combine(identity, body(0, count));
    balancer_.prepare(threads);
    seconds_.assign(static_cast<std::size_t>(threads), 0.0);
    results_.assign(static_cast<std::size_t>(threads), identity);
    int threads_that_ran = 1;
#pragma omp parallel num_threads(threads)
    {
      const int team = omp_get_num_threads(), thread = omp_get_thread_num();
      const auto [first, last] = balancer_.share(thread, team, count);
      const double started = omp_get_wtime();
      results_[static_cast<std::size_t>(thread)] = body(first, last);
      seconds_[static_cast<std::size_t>(thread)] = omp_get_wtime() - started;
      if (thread == 0) threads_that_ran = team;
    }
    if (threads_that_ran == threads) balancer_.took(seconds_, count);
    Result combined = identity;
    for (const Result& r : results_) combined = combine(combined, r);
    return combined;
  }

  const RangeBalancer& balancer() const { return balancer_; }

 private:
  RangeBalancer balancer_;
  std::vector<double> seconds_;
  std::vector<Result> results_;
};

}  // namespace ugm
