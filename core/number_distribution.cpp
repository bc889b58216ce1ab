#include "core/number_distribution.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace ugm {

namespace {

struct WorkspaceFree {
  void operator()(gsl_integration_workspace* w) const { gsl_integration_workspace_free(w); }
};

constexpr std::size_t quadrature_intervals = 200;
constexpr double quadrature_relative_tolerance = 1e-10;

std::vector<double> grid_nodes(const VolumeGradation& gradation, std::size_t grid_points) {
  const double lo = gradation.min_diameter_m(), hi = gradation.max_diameter_m();
  std::vector<double> nodes = gradation.breakpoints_m();
  const double ratio = std::pow(hi / lo, 1.0 / static_cast<double>(grid_points - 1));
  double d = lo;
  for (std::size_t i = 0; i < grid_points; ++i, d *= ratio) nodes.push_back(std::min(d, hi));
  nodes.push_back(lo);
  nodes.push_back(hi);
  std::sort(nodes.begin(), nodes.end());
  // Nodes closer than a part in 1e12 are the same sieve reached twice.
  nodes.erase(std::unique(nodes.begin(), nodes.end(),
                          [](double a, double b) { return std::abs(a - b) <= 1e-12 * b; }),
              nodes.end());
  return nodes;
}

}  // namespace

NumberDistribution::NumberDistribution(const VolumeGradation& gradation, std::size_t grid_points) {
  if (grid_points < 2) throw std::invalid_argument("NumberDistribution: need at least 2 grid points");
  diameters_m_ = grid_nodes(gradation, grid_points);

  std::unique_ptr<gsl_integration_workspace, WorkspaceFree> workspace(
      gsl_integration_workspace_alloc(quadrature_intervals));
  auto integrand = [](double d, void* params) {
    const auto* g = static_cast<const VolumeGradation*>(params);
    const double d2 = d * d;
    return g->passing_fraction(d) / (d2 * d2);
  };
  gsl_function function;
  function.function = +integrand;
  function.params = const_cast<VolumeGradation*>(&gradation);

  // The GSL default handler aborts the process; report failures as exceptions instead.
  gsl_error_handler_t* previous_handler = gsl_set_error_handler_off();
  cumulative_.resize(diameters_m_.size());
  double integral = 0.0;  // Int_{dmin}^{d} G_V / p^4 dp
  for (std::size_t k = 0; k < diameters_m_.size(); ++k) {
    if (k > 0) {
      double piece = 0.0, error = 0.0;
      const int status = gsl_integration_qag(&function, diameters_m_[k - 1], diameters_m_[k], 0.0,
                                             quadrature_relative_tolerance, quadrature_intervals,
                                             GSL_INTEG_GAUSS21, workspace.get(), &piece, &error);
      if (status != GSL_SUCCESS) {
        gsl_set_error_handler(previous_handler);
        throw std::runtime_error(std::string("NumberDistribution: quadrature failed: ") + gsl_strerror(status));
      }
      integral += piece;
    }
    const double d = diameters_m_[k];
    cumulative_[k] = gradation.passing_fraction(d) / (d * d * d) + 3.0 * integral;  // eq. 26 / beta
  }
  gsl_set_error_handler(previous_handler);

  const double unnormalised_total = cumulative_.back();
  for (double& value : cumulative_) value /= unnormalised_total;  // beta
  cumulative_.back() = 1.0;
  mean_particle_volume_m3_ = M_PI / 6.0 / unnormalised_total;
}

double NumberDistribution::cumulative(double d) const {
  if (d <= diameters_m_.front()) return 0.0;
  if (d >= diameters_m_.back()) return 1.0;
  const auto upper = std::upper_bound(diameters_m_.begin(), diameters_m_.end(), d);
  const std::size_t k = static_cast<std::size_t>(upper - diameters_m_.begin());
  const double w = (d - diameters_m_[k - 1]) / (diameters_m_[k] - diameters_m_[k - 1]);
  return cumulative_[k - 1] + w * (cumulative_[k] - cumulative_[k - 1]);
}

double NumberDistribution::diameter_at(double quantile) const {
  if (!(quantile >= 0.0 && quantile <= 1.0))
    throw std::invalid_argument("NumberDistribution: quantile must lie in [0, 1], got " + std::to_string(quantile));
  const auto upper = std::upper_bound(cumulative_.begin(), cumulative_.end(), quantile);
  if (upper == cumulative_.end()) return diameters_m_.back();
  const std::size_t k = static_cast<std::size_t>(upper - cumulative_.begin());
  if (k == 0) return diameters_m_.front();
  const double w = (quantile - cumulative_[k - 1]) / (cumulative_[k] - cumulative_[k - 1]);
  return diameters_m_[k - 1] + w * (diameters_m_[k] - diameters_m_[k - 1]);
}

double NumberDistribution::mean_particle_volume_m3() const { return mean_particle_volume_m3_; }

std::vector<double> sample_diameters(const NumberDistribution& distribution, std::size_t count,
                                     SeededRandom& random, SizeSampling sampling) {
  if (count > max_dem_particles)
    throw std::invalid_argument("sample_diameters: " + std::to_string(count) + " particles; at most " + std::to_string(max_dem_particles) +
                                " can be drawn (a smaller mass, or coarser sizes)");
  std::vector<double> diameters(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double u = random.uniform_open();
    const double quantile =
        sampling == SizeSampling::stratified ? (static_cast<double>(i) + u) / static_cast<double>(count) : u;
    diameters[i] = distribution.diameter_at(quantile);
  }
  // Strata come out sorted by size; the order of creation must not be.
  if (sampling == SizeSampling::stratified) random.shuffle(diameters);
  return diameters;
}

std::size_t particle_count_for_solid_volume(const NumberDistribution& distribution, double solid_volume_m3) {
  if (!(solid_volume_m3 > 0.0))
    throw std::invalid_argument("particle_count_for_solid_volume: volume must be positive, got " +
                                std::to_string(solid_volume_m3) + " m3");
  const double count = std::round(solid_volume_m3 / distribution.mean_particle_volume_m3());
  // Saturate rather than overflow the conversion (1e30 g is finite too); callers bound the count.
  constexpr double saturated = 1e18;
  return static_cast<std::size_t>(std::clamp(count, 1.0, saturated));
}

}  // namespace ugm
