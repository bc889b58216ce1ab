#include "calib/candidate_screening.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "calib/calibration.hpp"
#include "calib/resieved_run.hpp"
#include "core/model_registry.hpp"

namespace ugm {

namespace {

Eigen::VectorXd as_vector(const Residuals& r) { return Eigen::Map<const Eigen::VectorXd>(r.values.data(), static_cast<Eigen::Index>(r.values.size())); }

// The two points of a derivative in one parameter and the distance between them: central where both
// sides are valid, else one-sided. `base_model`, when given, stands for a point whose parameter is at
// its base value: a candidate's variant there is the base model bit for bit (the variants' base-value
// property), so its runs are the fit's own and need not be simulated under another name (the one-sided
// max_fractures saves a point).
struct DifferencePoints {
  ModelParameters ahead, behind;
  double distance = 0.0;
};

DifferencePoints difference_points(const ModelParameters& at, const std::string& name, double step, const ModelParameters* base_model = nullptr) {
  const ParameterDeclaration* d = builtin_model_registry().find_parameter(name);
  const double value = at.value(name);
  ModelParameters plus = at, minus = at;
  const bool up = d->physical.contains(value + step), down = d->physical.contains(value - step);
  if (!up && !down) throw std::invalid_argument("screening: " + name + " = " + std::to_string(value) + " cannot move by " + std::to_string(step));
  plus.set(name, up ? value + step : value);
  minus.set(name, down ? value - step : value);
  const double distance = plus.value(name) - minus.value(name);
  auto base_or = [&](const ModelParameters& p) { return base_model && p.value(name) == d->default_value ? *base_model : p; };
  return {base_or(plus), base_or(minus), distance};
}

using Landed = std::function<void(const SeedRuns&)>;

struct Sensitivity {
  Eigen::VectorXd values;
  std::vector<std::string> seeds_left_out;  // pairs whose run failed at one of the two points
};

// From every seed pair when all ran; when one failed (recorded so), from the pairs that ran at both
// points, so that one seed's rate check does not cost the candidate its screening.
Sensitivity sensitivity(JointObjective& objective, const ModelParameters& at, const std::string& name, double step, int& points,
                        const Landed& landed, const ModelParameters* base_model = nullptr) {
  const auto [plus, minus, distance] = difference_points(at, name, step, base_model);
  Sensitivity out;
  try {
    const Eigen::VectorXd rp = as_vector(objective.evaluate(plus, landed).residuals);
    const Eigen::VectorXd rm = as_vector(objective.evaluate(minus, landed).residuals);
    out.values = (rp - rm) / distance;
  } catch (const std::runtime_error&) {
    const JointObjective::PairedDifference d = objective.difference_over_completed_pairs(plus, minus, landed);
    out.values = Eigen::Map<const Eigen::VectorXd>(d.values.data(), static_cast<Eigen::Index>(d.values.size())) / distance;
    out.seeds_left_out = d.dropped;
  }
  points += 2;
  return out;
}

// A fitted parameter's step: the fit's Jacobian step, so its Jacobian points are reused.
double base_step(const ModelParameters& fit, const std::string& name, double jacobian_step_relative) {
  return jacobian_step(fit.value(name), default_bounds(name), jacobian_step_relative);
}

// A variant's own parameter at its base value is the fit's model; a base parameter (mu_wall) is the
// fit's own already.
const ModelParameters* variant_base(const ModelParameters& fit, const Candidate& c) { return c.role == "contact" ? nullptr : &fit; }

// An instrument's parameter moves the record, not the runs: the fit's runs read twice (a point reads
// the record as its own instrument does; its runs are the fit's, recorded).
Eigen::VectorXd reading_sensitivity(JointObjective& objective, const ModelParameters& fit, const Candidate& c, const Landed& landed) {
  const auto [plus, minus, distance] = difference_points(with_candidate_variant(fit, c), c.parameter, c.step);
  const Eigen::VectorXd rp = as_vector(objective.evaluate(plus, landed).residuals);
  const Eigen::VectorXd rm = as_vector(objective.evaluate(minus, landed).residuals);
  return (rp - rm) / distance;
}

// A fragment rule moves the sieve analysis, not the runs: the fit's runs re-sieved at both points
// (resieved_run.hpp), at no cost. A run that cannot be re-sieved throws (the candidate is then not
// screened, and says why).
Eigen::VectorXd resieved_sensitivity(JointObjective& objective, const ModelParameters& fit, const Candidate& c, const Landed& landed) {
  const auto [plus, minus, distance] = difference_points(with_candidate_variant(fit, c), c.parameter, c.step);
  const JointObjective::Point& at_fit = objective.evaluate(fit, landed);
  std::vector<double> ahead_values, behind_values;
  for (std::size_t e = 0; e < at_fit.runs.size(); ++e) {
    const Experiment& experiment = objective.experiments()[e];
    std::vector<RunResult> ahead, behind;
    for (const RunResult& run : at_fit.runs[e].runs) {
      ahead.push_back(resieved(experiment, run, plus));
      behind.push_back(resieved(experiment, run, minus));
    }
    const Residuals ra = residuals(objective.targets()[e], objective.objective(), ahead);
    const Residuals rb = residuals(objective.targets()[e], objective.objective(), behind);
    ahead_values.insert(ahead_values.end(), ra.values.begin(), ra.values.end());
    behind_values.insert(behind_values.end(), rb.values.begin(), rb.values.end());
  }
  const Eigen::Map<const Eigen::VectorXd> ra(ahead_values.data(), static_cast<Eigen::Index>(ahead_values.size()));
  const Eigen::Map<const Eigen::VectorXd> rb(behind_values.data(), static_cast<Eigen::Index>(behind_values.size()));
  return (ra - rb) / distance;
}

}  // namespace

std::pair<ModelParameters, ModelParameters> base_direction_points(const ModelParameters& fit, const std::string& name, double jacobian_step_relative) {
  const auto [plus, minus, distance] = difference_points(fit, name, base_step(fit, name, jacobian_step_relative));
  return {plus, minus};
}

bool is_simulated_candidate(const Candidate& c) { return c.role != "instrument" && c.role != "fragments"; }

std::string Candidate::label() const { return role + " " + variant + ": " + parameter; }

std::vector<Candidate> builtin_candidates(const ModelParameters& fit, const std::vector<std::string>& fitted) {
  const ModelRegistry& registry = builtin_model_registry();
  std::vector<Candidate> out;
  auto step_of = [](const ParameterDeclaration& d) {
    return is_whole_number_parameter(d.name) ? 1.0 : 0.05 * (d.search_upper - d.search_lower);  // a count: the next one
  };
  for (ModelRole role : all_model_roles) {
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

ModelParameters with_candidate_variant(const ModelParameters& fit, const Candidate& c) {
  ModelParameters at = fit;
  if (c.role != "contact")
    for (ModelRole role : all_model_roles)
      if (role_name(role) == c.role) at.variant_of(role) = c.variant;
  at.validate();
  return at;
}

bool is_whole_number_parameter(const std::string& name) { return name == "max_fractures"; }

std::vector<ModelParameters> screening_points(const ModelParameters& fit, const std::vector<std::string>& fitted,
                                              const std::vector<Candidate>& candidates, double jacobian_step_relative) {
  std::vector<ModelParameters> points{fit};
  auto add_pair = [&](const ModelParameters& at, const std::string& name, double step, const ModelParameters* base_model) {
    const auto [plus, minus, distance] = difference_points(at, name, step, base_model);
    points.push_back(plus);
    points.push_back(minus);
  };
  for (const std::string& name : fitted) add_pair(fit, name, base_step(fit, name, jacobian_step_relative), nullptr);
  for (const Candidate& c : candidates)
    if (is_simulated_candidate(c)) add_pair(with_candidate_variant(fit, c), c.parameter, c.step, variant_base(fit, c));
  return points;
}

nlohmann::ordered_json Screening::to_json() const {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const CandidateScore& s : scores)
    rows.push_back({{"candidate", s.candidate.label()}, {"role", s.candidate.role}, {"variant", s.candidate.variant},
                    {"parameter", s.candidate.parameter}, {"step", s.candidate.step}, {"statistic", s.test.statistic},
                    {"p_value", s.test.p_value}, {"p_holm", s.p_holm}, {"flagged", s.flagged()},
                    {"absorbed_share", s.test.absorbed_share}, {"one_step_change", s.test.step}, {"one_step_stderr", s.test.step_stderr},
                    {"not_screened", s.not_screened.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(s.not_screened)},
                    {"seeds_left_out", s.seeds_left_out}});
  return {{"rule", "Rao's score statistic LM = (s_perp . r)^2 / |s_perp|^2, s the residuals' sensitivity to the candidate's parameter at "
                   "its base value with the fitted parameters' directions projected out; chi-square 1 under the base model; Holm across "
                   "the candidates; flagged when the adjusted p < 0.05"},
          {"base_points", base_points},
          {"base_seeds_left_out", base_seeds_left_out},
          {"candidate_points", candidate_points},
          {"candidates", rows}};
}

Screening screen_candidates(JointObjective& objective, const ModelParameters& fit, const std::vector<std::string>& fitted,
                            const std::vector<Candidate>& candidates, double jacobian_step_relative, const Landed& landed) {
  Screening out;
  // The residual scales pooled with the seed scatter at the fit, unless a fit pooled them already.
  bool pooled = true;
  for (const MeasuredTargets& t : objective.targets()) pooled = pooled && t.pooled;
  const Residuals& at_fit = objective.evaluate(fit, landed, !pooled).residuals;
  const Eigen::VectorXd r = as_vector(at_fit);
  out.residual_names = at_fit.names;
  out.base_points = 1;
  Eigen::MatrixXd J(r.size(), static_cast<Eigen::Index>(fitted.size()));
  for (std::size_t i = 0; i < fitted.size(); ++i) {
    const Sensitivity d = sensitivity(objective, fit, fitted[i], base_step(fit, fitted[i], jacobian_step_relative), out.base_points, landed);
    J.col(static_cast<Eigen::Index>(i)) = d.values;
    for (const std::string& left : d.seeds_left_out) out.base_seeds_left_out.push_back(fitted[i] + ": " + left);
  }
  std::vector<double> p;
  for (const Candidate& c : candidates) {
    Eigen::VectorXd s = Eigen::VectorXd::Zero(r.size());
    std::string not_screened;
    std::vector<std::string> seeds_left_out;
    try {
      if (c.role == "instrument") {
        s = reading_sensitivity(objective, fit, c, landed);
      } else if (c.role == "fragments") {
        s = resieved_sensitivity(objective, fit, c, landed);
      } else {
        Sensitivity d = sensitivity(objective, with_candidate_variant(fit, c), c.parameter, c.step, out.candidate_points, landed, variant_base(fit, c));
        s = d.values;
        seeds_left_out = std::move(d.seeds_left_out);
      }
    } catch (const std::runtime_error& failed) {  // fewer than two seed pairs ran at both of its points
      not_screened = failed.what();
    }
    // A parameter that moves no residual by more than round-off over its step is not seen at all
    // (a fragment rule when the sieves are not among the residuals).
    if (s.norm() * c.step < 1e-9) s.setZero();
    CandidateScore score{c, score_test(r, J, s), s, not_screened, seeds_left_out};
    p.push_back(score.test.p_value);
    out.scores.push_back(score);
  }
  const std::vector<double> adjusted = holm_adjusted(p);
  for (std::size_t i = 0; i < out.scores.size(); ++i) out.scores[i].p_holm = adjusted[i];
  out.residuals = r;
  out.base_directions = J;
  return out;
}

}  // namespace ugm
