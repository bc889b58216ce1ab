#pragma once
// Failure law of MODEL.md §5 (the paper's eqs. 15-16): a Weibull weakest-link failure stress per
// particle, drawn once as a quantile u, turned into a critical force at each contact's R0. The base
// law of the contact-failure role (core/failure_law.hpp).

#include "core/failure_law.hpp"

namespace ugm {

struct WeibullParameters {
  double weibull_stress_Pa;            // sigma_w: sets the median strength
  double weibull_modulus;              // m: sets the scatter
  double reference_volume_m3 = 6.25e-3 * 6.25e-3 * 6.25e-3;  // Vref = (6.25 mm)^3, eq. 16
};

class WeibullFailure final : public FailureLaw {
 public:
  static constexpr const char* registry_name = "weibull";
  explicit WeibullFailure(const WeibullParameters& parameters);
  std::string name() const override { return registry_name; }
  // sigma_w in MPa, as the command line and the run database name it.
  ParameterSet parameters() const override;

  const WeibullParameters& weibull_parameters() const { return parameters_; }

  // eq. 16 inverted at S = u: sigma_F = sigma_w [ -ln(1-u) Vref / R0^3 ]^(1/m).
  double failure_stress_Pa(double quantile, double effective_radius_m) const;
  // eq. 15: F_C = sigma_F R0^2.
  double critical_force_N(double quantile, double effective_radius_m) const;
  // eq. 16: S = 1 - exp[-(sigma/sigma_w)^m R0^3 / Vref], the probability of failure below sigma.
  double failure_probability(double stress_Pa, double effective_radius_m) const;

  // F_C factorises as strength_factor(u) * radius_factor(R0), so the hot loop can keep one number
  // per particle and one per contact and multiply: strength_factor = sigma_w (-ln(1-u) Vref)^(1/m),
  // radius_factor = R0^(2 - 3/m).
  double strength_factor(double quantile) const override;
  double radius_factor(double effective_radius_m) const override;
  // sigma_F ~ R0^(-3/m) (eq. 16): size_ratio^(-3/m).
  double strength_scale_for_size(double size_ratio) const override;

 private:
  WeibullParameters parameters_;
};

}  // namespace ugm
