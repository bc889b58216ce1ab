#pragma once
// The decisions of a diagnosis and their thresholds, named (issue 16 item 4): which tests raise an
// alarm, which candidates are named, when an extension predicts better, and the verdict's words.
// The command line only renders what is decided here.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "calib/candidate_screening.hpp"
#include "calib/misfit_signature.hpp"

namespace ugm {

// The family-wise false-alarm rate of a whole diagnosis: data the base model made get any verdict
// but "no misfit beyond the scatter" at most this often (Holm over every test of the family; the
// chi-square and normal approximations of the tests make it nominal, see calib/README).
constexpr double diagnosis_false_alarm_rate = 0.05;

// The most alarmed candidates refitted, strongest first, until one is a cause: each refit is a
// fit of its own (tens of K-seed points), so the cost stays bounded when nothing confirms.
constexpr int diagnosis_max_refits = 3;

// Every test of one diagnosis: each experiment's signature groups and each candidate's score.
struct AlarmFamily {
  struct Member {
    std::string name;          // "single_35kN: the curve", "candidate weakening repeated: max_fractures"
    double p_value = 1.0, p_holm = 1.0;
    bool alarm() const { return p_holm < diagnosis_false_alarm_rate; }
  };
  std::vector<Member> members;  // the signatures' groups first, then the candidates in screening order
  std::size_t first_candidate = 0;
  bool any() const;
  nlohmann::ordered_json to_json() const;
};
AlarmFamily alarm_family(const std::vector<MisfitSignature>& signatures, const Screening& screening);

// The candidates the family alarms on, strongest score first: the order in which a diagnosis
// names and confirms them. Indices into screening.scores.
std::vector<std::size_t> alarmed_candidates(const Screening& screening, const AlarmFamily& family);

// After a cause is taken (its direction added to J, the residuals r those of the extended fit),
// which of `among` still raise an alarm: score tests with J's directions projected out, Holm across
// `among` at the same rate, strongest first. A candidate that only repeats the cause drops out.
std::vector<std::size_t> still_alarmed(const Screening& screening, const Eigen::VectorXd& r, const Eigen::MatrixXd& J,
                                       const std::vector<std::size_t>& among);

// Two extensions that soften the same curve both predict the held-out data better. A challenger
// refitted side by side accounts for the first (the cause taken) when, once it is taken, the first
// no longer raises an alarm. Asked both ways: the one that accounts for the other, and not the
// reverse, is the cause (the encompassing principle: Mizon and Richard, Econometrica 54, 1986);
// both or neither, and the data cannot tell them apart. r_at_challenger: every experiment's
// residuals at the challenger's extended fit; J_with_challenger: the base directions and the
// challenger's; the test is still_alarmed's, on the first alone.
bool accounts_for(const Screening& screening, const Eigen::VectorXd& r_at_challenger, const Eigen::MatrixXd& J_with_challenger,
                  std::size_t first);

// Where a rival that predicts better too stands, from the two encompassing tests: whether it was
// still alarmed once the cause was taken, and whether the cause is once the rival is taken.
// the_cause: it accounts for the cause, not the reverse; accounted_for: the reverse; otherwise the
// data cannot tell them apart, each leaving the other alarmed or each accounting for the other.
enum class RivalStanding { the_cause, accounted_for, neither_accounts, each_accounts };
RivalStanding rival_standing(bool alarmed_once_cause_taken, bool cause_alarmed_once_taken);

// An extension predicts better when the held-out chi2 falls by more than its seed noise: the 95 %
// jackknife interval of the gain lies above zero. One that fits better but predicts no better is
// not a cause.
bool predicts_better(double chi2_gain, double gain_low);

struct CauseSummary {
  std::string label, parameter;
  double value = 0.0, low = 0.0, high = 0.0;
  double chi2_before = 0.0, chi2_after = 0.0, gain_low = 0.0, gain_high = 0.0;
  double curve_rms_before = 0.0, curve_rms_after = 0.0;
  bool held_out = false;  // there was an experiment to judge it on
  bool confirmed = false;
  bool seen_by_calibration = true;  // the calibration set can estimate its parameter (else it is not refitted)
  std::string failure{};  // its extended fit or a prediction stopped on a failed run (why): not judged
  // Confirmed but not the cause alone: the candidate that accounts for it (accounts_for), or the
  // one taken first, beside which it also predicts better, neither accounting for the other alone:
  // each leaves the other alarmed, or (each_accounts) each accounts for the other.
  std::string accounted_for_by{}, beside{};
  bool each_accounts = false;
};

// Two candidates that each leave the other alarmed may both act. Their extensions fitted together
// on the calibration set, judged on the held-out experiments against the base fit and against each
// alone: both are causes when the joint extension predicts better than each alone (the rule of
// predicts_better on the gain over it), and the data cannot tell them apart when it does not.
struct JointSummary {
  struct Member {
    std::string label, parameter;
    double value = 0.0, low = 0.0, high = 0.0;  // fitted together
    double chi2_alone = 0.0, gain_over_alone = 0.0, gain_low = 0.0, gain_high = 0.0;  // the held-out chi2 of it alone, and the joint's gain over it
  };
  std::vector<Member> members;  // the cause taken first, then its rival
  double chi2_before = 0.0, chi2_after = 0.0, gain_low = 0.0, gain_high = 0.0;  // against the base fit
  std::string failure{};  // its fit or a prediction stopped on a failed run (why): not judged
  std::string not_fitted{};  // why the two were not fitted together (one role's two variants, no refit left, nothing held out)
  bool better_than_each() const;  // predicts better than the base and than each alone
};

struct DiagnosisVerdict {
  std::string kind;  // "no misfit", "cause", "ambiguous", "unexplained"
  std::string text;  // one paragraph
  std::vector<std::string> causes;  // labels of the confirmed candidates
  std::vector<std::string> alternatives;  // "ambiguous": the candidates that each explain it, the first taken first
  nlohmann::ordered_json to_json() const;
};
// still_alarmed: candidates that still raise an alarm once the cause is taken (those among `named`
// are said with their judgement, the others as not refitted).
// Kinds: "cause" when a refitted candidate predicts better, or two fitted together predict better
// than each alone (JointSummary); "ambiguous" when one refitted side by side with it predicts better
// too and neither accounts for the other alone (CauseSummary::beside), and together they do not;
// "no misfit" when nothing alarms, or
// when only candidate scores alarm and every one of them, judged on held-out data, predicts no
// better (an in-sample lean that cross-validation does not bear out); "unexplained" otherwise (a
// signature group beyond the noise, or alarms with nothing held out to judge them on).
// together: the pair of an ambiguous verdict that each left the other alarmed, fitted together (or
// why not): "cause" naming both when their joint extension predicts better than each alone.
DiagnosisVerdict diagnosis_verdict(const AlarmFamily& family, const std::vector<MisfitSignature>& signatures,
                                   const std::vector<CauseSummary>& named, const std::vector<std::string>& still_alarmed = {},
                                   const std::optional<JointSummary>& together = std::nullopt);

}  // namespace ugm
