#include "core/weibull_failure.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/units.hpp"

namespace ugm {

WeibullFailure::WeibullFailure(const WeibullParameters& parameters) : parameters_(parameters) {
  if (!(parameters.weibull_stress_Pa > 0.0))
    throw std::invalid_argument("WeibullFailure: sigma_w must be positive, got " +
                                std::to_string(parameters.weibull_stress_Pa) + " Pa");
  if (!(parameters.weibull_modulus > 0.0))
    throw std::invalid_argument("WeibullFailure: Weibull modulus m must be positive, got " +
                                std::to_string(parameters.weibull_modulus));
  if (!(parameters.reference_volume_m3 > 0.0))
    throw std::invalid_argument("WeibullFailure: reference volume must be positive");
}

namespace {
void require_quantile(double quantile) {
  if (!(quantile > 0.0 && quantile < 1.0))
    throw std::invalid_argument("WeibullFailure: quantile must lie in (0, 1), got " +
                                std::to_string(quantile));
}
}  // namespace

double WeibullFailure::failure_stress_Pa(double quantile, double effective_radius_m) const {
  require_quantile(quantile);
  const double loaded_volume = effective_radius_m * effective_radius_m * effective_radius_m;
  return parameters_.weibull_stress_Pa *
         std::pow(-std::log1p(-quantile) * parameters_.reference_volume_m3 / loaded_volume,
                  1.0 / parameters_.weibull_modulus);
}

double WeibullFailure::critical_force_N(double quantile, double effective_radius_m) const {
  return failure_stress_Pa(quantile, effective_radius_m) * effective_radius_m * effective_radius_m;
}

double WeibullFailure::failure_probability(double stress_Pa, double effective_radius_m) const {
  if (stress_Pa <= 0.0) return 0.0;
  const double loaded_volume = effective_radius_m * effective_radius_m * effective_radius_m;
  return -std::expm1(-std::pow(stress_Pa / parameters_.weibull_stress_Pa, parameters_.weibull_modulus) *
                     loaded_volume / parameters_.reference_volume_m3);
}

ParameterSet WeibullFailure::parameters() const {
  return {{"sigma_w_MPa", units::Pa_to_MPa(parameters_.weibull_stress_Pa)}, {"m", parameters_.weibull_modulus}};
}

double WeibullFailure::strength_factor(double quantile) const {
  require_quantile(quantile);
  return parameters_.weibull_stress_Pa *
         std::pow(-std::log1p(-quantile) * parameters_.reference_volume_m3,
                  1.0 / parameters_.weibull_modulus);
}

double WeibullFailure::strength_scale_for_size(double size_ratio) const {
  return std::pow(size_ratio, -3.0 / parameters_.weibull_modulus);
}

double WeibullFailure::radius_factor(double effective_radius_m) const {
  return std::pow(effective_radius_m, 2.0 - 3.0 / parameters_.weibull_modulus);
}

}  // namespace ugm
