#pragma once
// The discrepancy analysis (`ugmcalib diagnose`, issue 16; calib/README "Diagnosis"): at a base fit,
// what the simulation gets wrong on each experiment (signatures), which candidate extension of the
// model accounts for it (the score screening over every experiment given), the extended model
// refitted on the calibration set and judged on the experiments it did not see, and one verdict.
// The experiments the fit used are the calibration set; the others are held out. Nothing here reads
// a dataset's provenance: the verdict comes from the measurements alone.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calib/calibration.hpp"
#include "calib/candidate_screening.hpp"
#include "calib/parameter_profile.hpp"
#include "calib/diagnosis_verdict.hpp"
#include "calib/held_out_misfit.hpp"
#include "calib/misfit_signature.hpp"

namespace ugm {

struct DiagnosisSpec {
  int seeds = 0;                         // K seed pairs per experiment; 0: the fit's
  int parallel_seeds = 0;
  RunOptions run;
  bool propagate = true;                 // the fit's parameter uncertainty in the signatures (J C J^T, J the screening's)
  std::vector<std::string> candidates;   // candidate parameters to screen; empty: every builtin one
  // Per extended fit: it starts from one Gauss-Newton step of the base parameters and the candidate
  // from the screening's derivatives; 0 keeps that step (its uncertainty from a Jacobian there).
  int refit_max_evals = 30;
  // Also refit side by side the alarmed candidates that no longer alarm once the cause is taken,
  // to ask whether they account for the cause as well (then: ambiguous). Off by default: each is a
  // fit of its own (a profile for mu_wall or a count); where it mattered in the power study (a
  // planted mu_wall taken for alpha) it cost two refits more. Within diagnosis_max_refits either way.
  bool refit_rivals = false;
  double jacobian_step_relative = 0.10;  // as the fit's, so its Jacobian runs are reused
};

// The experiments of a diagnosis: the calibration set first (as the fit names it), then the others.
// Throws when a calibration experiment is not among them, or one is given twice.
std::vector<Experiment> order_for_diagnosis(const FitRecord& fit, const std::vector<Experiment>& experiments);

// The objective of the screening and of the extended fits: the fit's, with the sieves wherever a
// repetition has both sieve analyses (a fragment rule is seen nowhere else).
ObjectiveSpec diagnosis_objective(const FitRecord& fit, const std::vector<Experiment>& experiments);

// What a diagnosis will simulate before it starts: the signature and screening points times K seeds
// per experiment, how many are recorded already, and a time from the recorded runs' wall times.
struct DiagnosisPlan {
  int points = 0, runs = 0, recorded = 0;
  double estimated_s = -1.0;            // -1: no recorded run of some experiment to time it by
  int extended_fit_runs_at_most = 0;    // per confirmed candidate: (max evals + Jacobian) x K x calibration
  std::string text() const;
};
DiagnosisPlan plan_diagnosis(const RunPlace& database, const FitRecord& fit, const std::vector<Experiment>& experiments,
                             const DiagnosisSpec& spec);

struct CandidateConfirmation {
  Candidate candidate;
  FitResult fit;                         // the extended fit on the calibration set
  double value = 0.0, low = 0.0, high = 0.0;  // the candidate's parameter and its 95 % interval
  std::string interval_method;
  std::optional<ParameterProfile> profile;  // a profiled candidate's profile on the calibration set (parameter_profile.hpp)
  std::vector<HeldOutComparison> held_out;
  double chi2_gain = 0.0, gain_low = 0.0, gain_high = 0.0;  // summed over the held-out experiments
  bool predicts_better() const;          // diagnosis_verdict.hpp's rule
  // Where it predicts better but is not the cause alone (diagnosis_verdict.hpp's accounts_for): the
  // label of the candidate that accounts for its alarm and not the reverse, or of the cause beside
  // which it predicts better too, neither or (each_accounts) each accounting for the other. Empty otherwise.
  std::string accounted_for_by, beside;
  bool each_accounts = false;
  nlohmann::ordered_json to_json() const;
};

// Two candidates confirmed side by side, each leaving the other alarmed, fitted together
// (diagnosis_verdict.hpp's JointSummary decides what that shows). Empty fit where they were not.
struct JointConfirmation {
  std::vector<Candidate> candidates;        // the cause taken first, then its rival
  FitResult fit;                            // both extensions and the base parameters, on the calibration set
  std::vector<HeldOutComparison> held_out;  // against the base fit
  std::vector<std::vector<HeldOutComparison>> over_alone;  // per candidate: against its extended fit alone
  JointSummary summary;
  nlohmann::ordered_json to_json() const;
};

struct Diagnosis {
  std::vector<std::string> calibration, held_out;
  std::vector<MisfitSignature> signatures;       // per experiment, in order
  Screening screening;
  AlarmFamily alarms;                            // signatures and candidates together
  std::vector<std::string> named;                // candidates refitted in turn (labels)
  std::vector<std::string> not_seen_by_calibration;  // alarmed, but the calibration set cannot estimate them: not refitted
  std::vector<std::string> not_judged;           // "label: why": its extended fit or a prediction stopped on a failed run
  std::vector<std::string> still_alarmed;        // after the cause: candidates still alarmed (those refitted side by side among them)
  std::vector<std::string> accounted_for_by_the_cause;  // alarmed, not once the cause is taken, and not refitted
                                                        // (whether they account for it too: refit_rivals)
  std::vector<CandidateConfirmation> confirmations;
  std::optional<JointConfirmation> together;     // the pair that each left the other alarmed, fitted together (or why not)
  DiagnosisVerdict verdict;
  std::vector<std::int64_t> run_ids;
  int runs_simulated = 0, runs_reused = 0;
  nlohmann::ordered_json to_json() const;
};

// progress hears of each stage and of each run that lands.
Diagnosis diagnose(const RunPlace& database, const FitRecord& fit, const std::vector<Experiment>& experiments,
                   const DiagnosisSpec& spec, const std::function<void(const std::string&)>& progress = {});

}  // namespace ugm
