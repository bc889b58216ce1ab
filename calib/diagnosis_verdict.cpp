#include "calib/diagnosis_verdict.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "calib/score_test.hpp"
#include "core/number_text.hpp"

namespace ugm {

bool AlarmFamily::any() const {
  return std::any_of(members.begin(), members.end(), [](const Member& m) { return m.alarm(); });
}

nlohmann::ordered_json AlarmFamily::to_json() const {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const Member& m : members) rows.push_back({{"test", m.name}, {"p_value", m.p_value}, {"p_holm", m.p_holm}, {"alarm", m.alarm()}});
  return {{"rule", "Holm's step-down over every signature group of every experiment and every candidate's score; an alarm where the "
                   "adjusted p < " + number_text(diagnosis_false_alarm_rate)},
          {"false_alarm_rate", diagnosis_false_alarm_rate},
          {"tests", rows}};
}

AlarmFamily alarm_family(const std::vector<MisfitSignature>& signatures, const Screening& screening) {
  AlarmFamily f;
  for (const MisfitSignature& s : signatures)
    for (const GroupTest& g : s.groups) f.members.push_back({s.experiment + ": " + g.name, g.p_value});
  f.first_candidate = f.members.size();
  for (const CandidateScore& c : screening.scores) f.members.push_back({"candidate " + c.candidate.label(), c.test.p_value});
  std::vector<double> p;
  for (const auto& m : f.members) p.push_back(m.p_value);
  const std::vector<double> adjusted = holm_adjusted(p);
  for (std::size_t i = 0; i < f.members.size(); ++i) f.members[i].p_holm = adjusted[i];
  return f;
}

std::vector<std::size_t> alarmed_candidates(const Screening& s, const AlarmFamily& family) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < s.scores.size(); ++i)
    if (family.members.at(family.first_candidate + i).alarm()) out.push_back(i);
  std::stable_sort(out.begin(), out.end(), [&](std::size_t a, std::size_t b) { return s.scores[a].test.statistic > s.scores[b].test.statistic; });
  return out;
}

std::vector<std::size_t> still_alarmed(const Screening& s, const Eigen::VectorXd& r, const Eigen::MatrixXd& J, const std::vector<std::size_t>& among) {
  std::vector<double> p, statistic;
  for (std::size_t i : among) {
    const ScoreTest t = score_test(r, J, s.scores.at(i).sensitivity);
    p.push_back(t.p_value), statistic.push_back(t.statistic);
  }
  const std::vector<double> adjusted = holm_adjusted(p);
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < among.size(); ++k)
    if (adjusted[k] < diagnosis_false_alarm_rate) order.push_back(k);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return statistic[a] > statistic[b]; });
  std::vector<std::size_t> out;
  for (std::size_t k : order) out.push_back(among[k]);
  return out;
}

bool accounts_for(const Screening& s, const Eigen::VectorXd& r_at_challenger, const Eigen::MatrixXd& J_with_challenger, std::size_t first) {
  return still_alarmed(s, r_at_challenger, J_with_challenger, {first}).empty();
}

RivalStanding rival_standing(bool alarmed_once_cause_taken, bool cause_alarmed_once_taken) {
  if (alarmed_once_cause_taken) return cause_alarmed_once_taken ? RivalStanding::neither_accounts : RivalStanding::the_cause;
  return cause_alarmed_once_taken ? RivalStanding::accounted_for : RivalStanding::each_accounts;
}

bool predicts_better(double chi2_gain, double gain_low) { return chi2_gain > 0.0 && gain_low > 0.0; }

bool JointSummary::better_than_each() const {
  if (!failure.empty() || !not_fitted.empty() || members.size() < 2) return false;
  if (!predicts_better(chi2_before - chi2_after, gain_low)) return false;
  return std::all_of(members.begin(), members.end(), [](const Member& m) { return predicts_better(m.gain_over_alone, m.gain_low); });
}

nlohmann::ordered_json DiagnosisVerdict::to_json() const {
  return {{"kind", kind}, {"text", text}, {"causes", causes}, {"alternatives", alternatives}};
}

DiagnosisVerdict diagnosis_verdict(const AlarmFamily& family, const std::vector<MisfitSignature>& signatures,
                                   const std::vector<CauseSummary>& named, const std::vector<std::string>& still_alarmed,
                                   const std::optional<JointSummary>& together) {
  DiagnosisVerdict v;
  auto g3 = [](double x) { return number_text(std::round(x * 1000) / 1000); };
  if (!family.any()) {
    double smallest = 1.0;
    std::string where;
    for (const auto& m : family.members)
      if (m.p_value < smallest) smallest = m.p_value, where = m.name;
    v.kind = "no misfit";
    v.text = "no misfit beyond the scatter: none of " + std::to_string(family.members.size()) + " tests raises an alarm at a family-wise rate of " +
             number_text(diagnosis_false_alarm_rate) + (where.empty() ? "" : " (the smallest p: " + g3(smallest) + ", " + where + ")");
    return v;
  }
  std::string causes, unconfirmed;
  for (const CauseSummary& c : named) {
    char text[640];
    if (c.confirmed && !c.accounted_for_by.empty()) {
      std::snprintf(text, sizeof text, "%s predicts better too (chi2 %s to %s), but %s accounts for it: once %s is taken %s no longer raises an alarm, and not the reverse",
                    c.label.c_str(), g3(c.chi2_before).c_str(), g3(c.chi2_after).c_str(), c.accounted_for_by.c_str(), c.accounted_for_by.c_str(),
                    c.label.c_str());
      unconfirmed += (unconfirmed.empty() ? "" : "; ") + std::string(text);
    } else if (c.confirmed) {
      std::snprintf(text, sizeof text, "%s = %s [%s, %s]; held-out misfit (chi2) from %s to %s (gain 95 %% [%s, %s]), curve rms %s %% to %s %%",
                    c.label.c_str(), g3(c.value).c_str(), g3(c.low).c_str(), g3(c.high).c_str(), g3(c.chi2_before).c_str(),
                    g3(c.chi2_after).c_str(), g3(c.gain_low).c_str(), g3(c.gain_high).c_str(), g3(c.curve_rms_before).c_str(),
                    g3(c.curve_rms_after).c_str());
      causes += (causes.empty() ? "" : c.beside.empty() ? "; " : "; or ") + std::string(text) +
                (c.beside.empty() ? ""
                 : c.each_accounts ? " (it and " + c.beside + " each account for the other: once either is taken the other no longer raises an alarm)"
                                         : " (once either of it and " + c.beside + " is taken the other still raises an alarm)");
      (c.beside.empty() ? v.causes : v.alternatives).push_back(c.label);
    } else if (!c.failure.empty()) {
      unconfirmed += (unconfirmed.empty() ? "" : "; ") + c.label + " could not be judged (" + c.failure + "): not confirmed";
    } else if (!c.seen_by_calibration) {
      unconfirmed += (unconfirmed.empty() ? "" : "; ") + c.label + " cannot be estimated from the calibration set (it does not move with " +
                     c.parameter + " beyond what the base parameters absorb): not confirmed";
    } else if (c.held_out) {
      std::snprintf(text, sizeof text, "%s fits it (%s = %s) but predicts no better on the held-out experiments (chi2 %s to %s, gain 95 %% [%s, %s])",
                    c.label.c_str(), c.parameter.c_str(), g3(c.value).c_str(), g3(c.chi2_before).c_str(), g3(c.chi2_after).c_str(),
                    g3(c.gain_low).c_str(), g3(c.gain_high).c_str());
      unconfirmed += (unconfirmed.empty() ? "" : "; ") + std::string(text);
    } else {
      unconfirmed += (unconfirmed.empty() ? "" : "; ") + c.label + " fits it (" + c.parameter + " = " + g3(c.value) +
                     ") but is not confirmed: no experiment was held out from the fit";
    }
  }
  if (!causes.empty()) {
    std::string left;
    for (const std::string& l : still_alarmed)
      if (std::none_of(named.begin(), named.end(), [&](const CauseSummary& c) { return c.label == l; })) left += (left.empty() ? "" : ", ") + l;
    auto rest_once = [&](const std::string& taken) {
      return (unconfirmed.empty() ? "" : "; not a cause: " + unconfirmed) +
             (left.empty() ? "" : "; still beyond the noise once " + taken + ", not refitted: " + left);
    };
    const std::string rest = rest_once("it is taken");
    if (v.alternatives.empty()) {
      v.kind = "cause";
      v.text = "cause: " + causes + rest;
      return v;
    }
    // A candidate refitted side by side predicts better too and neither accounts for the other's
    // alarm: both act, or the data cannot tell them apart. Fitted together, they are both causes
    // when the joint extension predicts better than each alone; otherwise naming one would be a guess.
    v.alternatives.insert(v.alternatives.begin(), v.causes.begin(), v.causes.end());
    v.causes.clear();
    if (together && together->better_than_each() && v.alternatives.size() == together->members.size()) {
      std::string values, over;
      for (const JointSummary::Member& m : together->members) {
        values += (values.empty() ? "" : " and ") + m.label + " = " + g3(m.value) + " [" + g3(m.low) + ", " + g3(m.high) + "]";
        over += (over.empty() ? "" : "; ") + m.label + " alone " + g3(m.chi2_alone) + " (gain 95 % [" + g3(m.gain_low) + ", " + g3(m.gain_high) + "])";
        v.causes.push_back(m.label);
      }
      v.alternatives.clear();
      v.kind = "cause";
      v.text = "causes acting together: " + values + ", fitted together; held-out misfit (chi2) from " + g3(together->chi2_before) + " to " +
               g3(together->chi2_after) + " (gain 95 % [" + g3(together->gain_low) + ", " + g3(together->gain_high) +
               "]), better than either alone (" + over + "); each leaves the other alarmed once it is taken" + rest_once("both are taken");
      return v;
    }
    std::string joint;
    if (together && !together->not_fitted.empty()) joint = "; not fitted together: " + together->not_fitted;
    else if (together && !together->failure.empty()) joint = "; fitted together, not judged: " + together->failure;
    else if (together) {
      std::string over;
      for (const JointSummary::Member& m : together->members)
        over += (over.empty() ? "" : "; ") + m.label + " alone " + g3(m.chi2_alone) + " (gain 95 % [" + g3(m.gain_low) + ", " + g3(m.gain_high) + "])";
      joint = "; fitted together they predict no better than each alone (held-out chi2 " + g3(together->chi2_after) + "; " + over + ")";
    }
    v.kind = "ambiguous";
    v.text = "a misfit that " + std::to_string(v.alternatives.size()) +
             " candidates each explain, which these data cannot tell apart (each predicts the held-out data better, and neither alone "
             "accounts for the other's misfit): " + causes + joint + rest;
    return v;
  }
  // Only candidate scores alarmed, and none of them predicts the held-out data better: the
  // calibration data lean towards an extension that cross-validation does not bear out, and no
  // observable misses beyond the noise. That is no misfit (the note says what did not hold up).
  bool signature_alarm = false;
  for (std::size_t i = 0; i < family.first_candidate && i < family.members.size(); ++i) signature_alarm = signature_alarm || family.members[i].alarm();
  bool judged = !named.empty();
  for (const CauseSummary& c : named) judged = judged && c.held_out;
  if (!signature_alarm && judged) {
    v.kind = "no misfit";
    v.text = "no misfit beyond the scatter: no observable misses beyond the noise, and the candidates the scores alarmed on do not "
             "hold up on the held-out experiments (" + unconfirmed + ")";
    return v;
  }
  std::string signature;
  for (const MisfitSignature& s : signatures)
    for (const std::string& g : s.beyond_noise()) signature += (signature.empty() ? "" : ", ") + s.experiment + ": " + g;
  std::string alarms;
  for (const auto& m : family.members)
    if (m.alarm()) alarms += (alarms.empty() ? "" : ", ") + m.name + " (p " + g3(m.p_holm) + " after Holm)";
  v.kind = "unexplained";
  v.text = "a misfit that no candidate explains; its signature: " + (signature.empty() ? std::string("no group beyond the noise alone") : signature) +
           "; the alarms: " + alarms + (unconfirmed.empty() ? "" : "; " + unconfirmed);
  return v;
}

}  // namespace ugm
