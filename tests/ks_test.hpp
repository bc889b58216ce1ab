#pragma once
// One-sample Kolmogorov-Smirnov statistic, for the distribution tests.

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

namespace ugm_test {

// sup |F_n(x) - F(x)| over the sample.
inline double ks_statistic(std::vector<double> sample, const std::function<double(double)>& cdf) {
  std::sort(sample.begin(), sample.end());
  const double n = static_cast<double>(sample.size());
  double d = 0.0;
  for (std::size_t i = 0; i < sample.size(); ++i) {
    const double f = cdf(sample[i]);
    d = std::max({d, (i + 1) / n - f, f - i / n});
  }
  return d;
}

// Asymptotic critical value of the KS statistic at the 1 % level: 1.628 / sqrt(n).
inline double ks_critical_1_percent(std::size_t n) { return 1.628 / std::sqrt(static_cast<double>(n)); }

}  // namespace ugm_test
