#include "calib/candidate_screening.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "calib/calibration.hpp"
#include "core/model_registry.hpp"

namespace ugm {

namespace {

Eigen::VectorXd as_vector(const Residuals& r) { return Eigen::Map<const Eigen::VectorXd>(r.values.data(), static_cast<Eigen::Index>(r.values.size())); }

// The residuals' derivative in one parameter: central where both sides are valid, else one-sided.
Eigen::VectorXd sensitivity(JointObjective& objective, const ModelParameters& at, const std::string& name, double step, int& points) {
  const ParameterDeclaration* d = builtin_model_registry().find_parameter(name);
  const double value = at.value(name);
  ModelParameters plus = at, minus = at;
  const bool up = d->physical.contains(value + step), down = d->physical.contains(value - step);
  if (!up && !down) throw std::invalid_argument("screening: " + name + " = " + std::to_string(value) + " cannot move by " + std::to_string(step));
  plus.set(name, up ? value + step : value);
  minus.set(name, down ? value - step : value);
  const Eigen::VectorXd rp = as_vector(objective.evaluate(plus).residuals);
  const Eigen::VectorXd rm = as_vector(objective.evaluate(minus).residuals);
  points += 2;
  return (rp - rm) / (plus.value(name) - minus.value(name));
}

}  // namespace

std::string Candidate::label() const { return role + " " + variant + ": " + parameter; }

std::vector<Candidate> builtin_candidates(const ModelParameters& fit, const std::vector<std::string>& fitted) {
  const ModelRegistry& registry = builtin_model_registry();
  std::vector<Candidate> out;
  auto step_of = [](const ParameterDeclaration& d) {
    const bool whole = d.name == "max_fractures";  // a count: the next one
    return whole ? 1.0 : 0.05 * (d.search_upper - d.search_lower);
  };
  for (ModelRole role : all_model_roles) {
    if (role == ModelRole::instrument) continue;
    const std::string& base = registry.base_variant(role);
    for (const VariantInfo& v : registry.variants(role)) {
      if (v.name == base) continue;
      for (const ParameterDeclaration& d : v.parameters) {
        if (registry.is_base_parameter(d.name)) continue;  // the role's shared ones (cw, ...)
        out.push_back({role_name(role), v.name, d.name, step_of(d)});
      }
    }
  }
  for (const ParameterDeclaration& d : registry.parameters_of({fit.failure, fit.weakening, fit.fragments, fit.instrument}))
    if (d.name == "mu_wall" && std::find(fitted.begin(), fitted.end(), d.name) == fitted.end())
      out.push_back({"contact", "base", d.name, step_of(d)});
  return out;
}

nlohmann::ordered_json Screening::to_json() const {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const CandidateScore& s : scores)
    rows.push_back({{"candidate", s.candidate.label()}, {"role", s.candidate.role}, {"variant", s.candidate.variant},
                    {"parameter", s.candidate.parameter}, {"step", s.candidate.step}, {"statistic", s.test.statistic},
                    {"p_value", s.test.p_value}, {"p_holm", s.p_holm}, {"flagged", s.flagged()},
                    {"absorbed_share", s.test.absorbed_share}, {"one_step_change", s.test.step}, {"one_step_stderr", s.test.step_stderr}});
  return {{"rule", "Rao's score statistic LM = (s_perp . r)^2 / |s_perp|^2, s the residuals' sensitivity to the candidate's parameter at "
                   "its base value with the fitted parameters' directions projected out; chi-square 1 under the base model; Holm across "
                   "the candidates; flagged when the adjusted p < 0.05"},
          {"base_points", base_points},
          {"candidate_points", candidate_points},
          {"candidates", rows}};
}

Screening screen_candidates(JointObjective& objective, const ModelParameters& fit, const std::vector<std::string>& fitted,
                            const std::vector<Candidate>& candidates, double jacobian_step_relative) {
  Screening out;
  // The residual scales pooled with the seed scatter at the fit, unless a fit pooled them already.
  bool pooled = true;
  for (const MeasuredTargets& t : objective.targets()) pooled = pooled && t.pooled;
  const Eigen::VectorXd r = as_vector(objective.evaluate(fit, {}, !pooled).residuals);
  out.base_points = 1;
  Eigen::MatrixXd J(r.size(), static_cast<Eigen::Index>(fitted.size()));
  for (std::size_t i = 0; i < fitted.size(); ++i) {
    const double h = jacobian_step(fit.value(fitted[i]), default_bounds(fitted[i]), jacobian_step_relative);
    J.col(static_cast<Eigen::Index>(i)) = sensitivity(objective, fit, fitted[i], h, out.base_points);
  }
  std::vector<double> p;
  for (const Candidate& c : candidates) {
    ModelParameters at = fit;
    if (c.role != "contact") {
      for (ModelRole role : all_model_roles)
        if (role_name(role) == c.role) at.variant_of(role) = c.variant;
    }
    at.validate();  // the candidate's variant at its parameter's base value: the fit's model, bit for bit
    Eigen::VectorXd s = sensitivity(objective, at, c.parameter, c.step, out.candidate_points);
    // A parameter that moves no residual by more than round-off over its step is not seen at all
    // (a fragment rule when the sieves are not among the residuals).
    if (s.norm() * c.step < 1e-9) s.setZero();
    CandidateScore score{c, score_test(r, J, s)};
    p.push_back(score.test.p_value);
    out.scores.push_back(score);
  }
  const std::vector<double> adjusted = holm_adjusted(p);
  for (std::size_t i = 0; i < out.scores.size(); ++i) out.scores[i].p_holm = adjusted[i];
  return out;
}

}  // namespace ugm
