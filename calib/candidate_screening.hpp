#pragma once
// Screening the candidate extensions of the model at a fit, without fitting any (issue 16 item 2):
// for each candidate, the sensitivity of the whole residual vector to its parameter at its base
// value (common random numbers: the objective's seeds; central differences where the parameter may
// move both ways), the sensitivity to the fitted base parameters likewise, and Rao's score statistic
// with the base directions projected out (calib/score_test.hpp); p-values Holm-adjusted across the
// candidates. Every run goes through the objective, so recorded runs are reused.
//
// Why central, and never forward from the fit's own runs (which would halve a dense screening's
// runs): such a difference carries the fit's seed noise, which is the noise of the residual it is
// dotted with, so the score is biased upwards under the null. Tried on the planted test of
// test_candidate_screening.cpp (2026-12-21): every statistic rose, max_fractures 4.4 -> 13.0, the
// compliance error (whose own derivative did not change) 3.7 -> 13.6, beta 1.9 -> 10.4.

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calib/joint_objective.hpp"
#include "calib/score_test.hpp"
#include "core/model_parameters.hpp"

namespace ugm {

struct Candidate {
  std::string role, variant, parameter;  // e.g. weakening, size-dependent, beta; the base variant for a base parameter (mu_wall)
  double step = 0.0;                     // the finite-difference step of its parameter
  std::string label() const;             // "weakening size-dependent: beta"
};

// Each variant's own parameters, and the base parameters that are not fitted and could be (mu_wall),
// with a step of 5 % of the parameter's search range (1 for a whole number, towards the inside at a
// physical bound). An instrument's parameters change the record, not the simulation: they are
// screened by re-reading the record at the fit's runs; a fragment rule changes the sieve analysis
// only, and is screened by re-sieving the fit's runs: neither costs a simulation.
std::vector<Candidate> builtin_candidates(const ModelParameters& fit, const std::vector<std::string>& fitted);

// The fit's model with the candidate's variant chosen, its parameter at its base value: the fit's
// model bit for bit (the variants' base-value property).
ModelParameters with_candidate_variant(const ModelParameters& fit, const Candidate& candidate);
bool is_whole_number_parameter(const std::string& name);  // max_fractures: a count
// Whether screening the candidate simulates: an instrument's parameter re-reads the record and a
// fragment rule re-sieves the recorded fractures (resieved_run.hpp), neither costing a run.
bool is_simulated_candidate(const Candidate& candidate);

// Every parameter point the screening simulates (the fit first), so a diagnosis can count the runs
// and what is already recorded before it starts.
std::vector<ModelParameters> screening_points(const ModelParameters& fit, const std::vector<std::string>& fitted,
                                              const std::vector<Candidate>& candidates, double jacobian_step_relative = 0.10);

// The two points of a fitted parameter's derivative in the screening (central, one-sided at a
// bound), so a diagnosis can carry the fit's uncertainty into its signatures with the same runs.
std::pair<ModelParameters, ModelParameters> base_direction_points(const ModelParameters& fit, const std::string& name,
                                                                 double jacobian_step_relative = 0.10);

struct CandidateScore {
  Candidate candidate;
  ScoreTest test;
  Eigen::VectorXd sensitivity;  // d residuals / d parameter, before the projection
  // Why the candidate could not be screened (fewer than two seed pairs ran at both of its points,
  // e.g. not quasi-static): it then scores nothing and says so, and the others are screened as ever.
  std::string not_screened;
  // Seed pairs left out of its derivative, each with why (a run of one of its points failed): the
  // derivative is then the other pairs'. Empty when every pair ran.
  std::vector<std::string> seeds_left_out;
  double p_holm = 1.0;
  bool flagged() const { return p_holm < 0.05; }
};

struct Screening {
  std::vector<CandidateScore> scores;  // in the order of the candidates
  int base_points = 0, candidate_points = 0;  // parameter points evaluated (each K seeds per experiment)
  std::vector<std::string> base_seeds_left_out;  // the fitted parameters' derivatives' (as a candidate's)
  Eigen::VectorXd residuals;                   // at the fit
  Eigen::MatrixXd base_directions;             // d residuals / d fitted parameters
  std::vector<std::string> residual_names;
  nlohmann::ordered_json to_json() const;
};

// fit: the base model at the fitted values; fitted: the names the fit fitted (their directions are
// projected out); jacobian_step_relative: as the fit's (so its Jacobian points are reused).
// `landed` hears of each point's runs that were not yet memoised (to count them and link them to a study).
Screening screen_candidates(JointObjective& objective, const ModelParameters& fit, const std::vector<std::string>& fitted,
                            const std::vector<Candidate>& candidates, double jacobian_step_relative = 0.10,
                            const std::function<void(const SeedRuns&)>& landed = {});

}  // namespace ugm
