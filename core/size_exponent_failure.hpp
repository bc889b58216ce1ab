#pragma once
// Variant `failure size-exponent` (issue 15): Weibull's weakest link with the loaded volume scaling
// as R0^alpha instead of R0^3, sigma_F = sigma_w [ -ln(1-u) (Vref / R0^3)^(alpha/3) ]^(1/m), so the
// size effect on strength is sigma_F ~ R0^(-alpha/m): alpha < 3 weakens large particles less than
// the base model does, alpha > 3 more. Vref = (6.25 mm)^3 as in eq. 16, so sigma_w keeps its
// meaning at the reference size. F_C = sigma_F R0^2 factorises as the base law's:
// strength_factor = sigma_w (-ln(1-u) Vref^(alpha/3))^(1/m), radius_factor = R0^(2 - alpha/m).
// alpha = 3 is the base model bit for bit: pow(Vref, 1) is Vref and alpha/m is 3/m.

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/failure_law.hpp"
#include "core/units.hpp"
#include "core/weibull_failure.hpp"

namespace ugm {

class SizeExponentFailure final : public FailureLaw {
 public:
  static constexpr const char* registry_name = "size-exponent";

  SizeExponentFailure(const WeibullParameters& weibull, double alpha) : weibull_(weibull), alpha_(alpha) {
    WeibullFailure check(weibull);  // the same refusals as the base law
    if (!(alpha > 0.0 && std::isfinite(alpha)))
      throw std::invalid_argument("size-exponent failure: alpha must be positive, got " + std::to_string(alpha));
  }
  std::string name() const override { return registry_name; }
  ParameterSet parameters() const override {
    return {{"sigma_w_MPa", units::Pa_to_MPa(weibull_.weibull_stress_Pa)}, {"m", weibull_.weibull_modulus}, {"alpha", alpha_}};
  }
  double strength_factor(double quantile) const override {
    if (!(quantile > 0.0 && quantile < 1.0))
      throw std::invalid_argument("size-exponent failure: quantile must lie in (0, 1), got " + std::to_string(quantile));
    return weibull_.weibull_stress_Pa *
           std::pow(-std::log1p(-quantile) * std::pow(weibull_.reference_volume_m3, alpha_ / 3.0), 1.0 / weibull_.weibull_modulus);
  }
  double radius_factor(double effective_radius_m) const override {
    return std::pow(effective_radius_m, 2.0 - alpha_ / weibull_.weibull_modulus);
  }
  double strength_scale_for_size(double size_ratio) const override { return std::pow(size_ratio, -alpha_ / weibull_.weibull_modulus); }

 private:
  WeibullParameters weibull_;
  double alpha_;
};

}  // namespace ugm
