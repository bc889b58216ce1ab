#include "core/range_balancer.hpp"

#include <algorithm>
#include <cmath>

namespace ugm {

namespace {
constexpr double damping = 0.5;           // of the move to the shares that would have balanced
constexpr double smallest_share = 0.02;   // of the range: a thread keeps some work to be timed on
}  // namespace

void RangeBalancer::prepare(int threads) {
  // Every count up to `threads`: OpenMP may run a region with fewer threads than it was asked for.
  if (static_cast<int>(bounds_by_threads_.size()) <= threads) bounds_by_threads_.resize(static_cast<std::size_t>(threads) + 1);
  for (int count = 1; count <= threads; ++count) {
    std::vector<double>& b = bounds_by_threads_[static_cast<std::size_t>(count)];
    if (b.empty())
      for (int t = 0; t <= count; ++t) b.push_back(double(t) / double(count));
  }
}

const std::vector<double>& RangeBalancer::boundaries(int threads) const {
  return bounds_by_threads_.at(static_cast<std::size_t>(threads));
}

std::pair<long, long> RangeBalancer::share(int thread, int threads, long count) const {
  const std::vector<double>& b = boundaries(threads);
  const auto at = [&](int t) {
    return t == threads ? count : static_cast<long>(std::llround(b[static_cast<std::size_t>(t)] * double(count)));
  };
  return {at(thread), at(thread + 1)};
}

void RangeBalancer::took(const std::vector<double>& seconds, long count) {
  const int threads = static_cast<int>(seconds.size());
  if (threads < 2 || count < 2 * threads) return;
  prepare(threads);
  std::vector<double>& edges = bounds_by_threads_[static_cast<std::size_t>(threads)];
  // Each thread's cost per unit of the range, then the boundaries at which every thread would
  // take the same time: the cumulative cost split into equal parts.
  std::vector<double> density(static_cast<std::size_t>(threads));
  double total = 0.0;
  for (int t = 0; t < threads; ++t) {
    const double width = edges[static_cast<std::size_t>(t) + 1] - edges[static_cast<std::size_t>(t)];
    const double s = std::max(seconds[static_cast<std::size_t>(t)], 0.0);
    density[static_cast<std::size_t>(t)] = width > 0.0 ? s / width : 0.0;
    total += s;
  }
  if (!(total > 0.0) || !std::isfinite(total)) return;
  std::vector<double> target(edges);
  for (int k = 1; k < threads; ++k) {
    double wanted = total * double(k) / double(threads), covered = 0.0;
    for (int t = 0; t < threads; ++t) {
      const double lo = edges[static_cast<std::size_t>(t)], hi = edges[static_cast<std::size_t>(t) + 1];
      const double cost = density[static_cast<std::size_t>(t)] * (hi - lo);
      if (covered + cost >= wanted || t == threads - 1) {
        const double d = density[static_cast<std::size_t>(t)];
        target[static_cast<std::size_t>(k)] = d > 0.0 ? std::min(hi, lo + (wanted - covered) / d) : hi;
        break;
      }
      covered += cost;
    }
  }
  for (int k = 1; k < threads; ++k) {
    double b = edges[static_cast<std::size_t>(k)] + damping * (target[static_cast<std::size_t>(k)] - edges[static_cast<std::size_t>(k)]);
    const double lo = edges[static_cast<std::size_t>(k) - 1] + smallest_share;
    const double hi = 1.0 - smallest_share * double(threads - k);
    edges[static_cast<std::size_t>(k)] = std::clamp(b, lo, hi);
  }
}

}  // namespace ugm
