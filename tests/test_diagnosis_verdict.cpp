// The decisions of a diagnosis on made-up screenings whose answer is known: the family of tests
// and its Holm adjustment, the candidates named in turn (one that only repeats a named one is not
// named again), when an extension predicts better, and the verdict's three kinds. No simulation.

#include <catch2/catch.hpp>

#include <random>

#include "calib/diagnosis_verdict.hpp"
#include "calib/fit_file.hpp"
#include "calib/objective.hpp"
#include "tests/test_paths.hpp"

namespace {

// m residuals of unit noise, two base directions, and candidates given by their sensitivities.
ugm::Screening screening_of(const Eigen::VectorXd& r, const Eigen::MatrixXd& J, const std::vector<Eigen::VectorXd>& s) {
  ugm::Screening out;
  out.residuals = r;
  out.base_directions = J;
  std::vector<double> p;
  for (std::size_t i = 0; i < s.size(); ++i) {
    ugm::CandidateScore c{{"weakening", "v" + std::to_string(i), "p" + std::to_string(i), 0.1}, ugm::score_test(r, J, s[i]), s[i], "", {}};
    p.push_back(c.test.p_value);
    out.scores.push_back(c);
  }
  const auto adjusted = ugm::holm_adjusted(p);
  for (std::size_t i = 0; i < out.scores.size(); ++i) out.scores[i].p_holm = adjusted[i];
  return out;
}

ugm::MisfitSignature quiet_signature(const std::string& id, double p_curve) {
  ugm::MisfitSignature s;
  s.experiment = id;
  s.groups.push_back({"the curve", 10.0, 10, p_curve, p_curve});
  s.groups.push_back({"Bg", 0.5, 1, 0.48, 0.48});
  return s;
}

// A family of one signature group and the candidates' scores (each: its name, p and Holm p).
ugm::AlarmFamily family_of(const ugm::AlarmFamily::Member& group, const std::vector<ugm::AlarmFamily::Member>& candidates) {
  ugm::AlarmFamily family;
  family.members.push_back(group);
  family.members.insert(family.members.end(), candidates.begin(), candidates.end());
  family.first_candidate = 1;
  return family;
}

// m residuals: two base directions (a level and a slope) and unit noise from `seed`.
struct MadeUpResiduals {
  Eigen::MatrixXd J;
  Eigen::VectorXd noise;
};
MadeUpResiduals made_up(int m, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit;
  MadeUpResiduals out{Eigen::MatrixXd(m, 2), Eigen::VectorXd(m)};
  for (int k = 0; k < m; ++k) out.J(k, 0) = 1.0, out.J(k, 1) = k / double(m), out.noise(k) = unit(rng);
  return out;
}

// A direction over m residuals, f(k) at residual k.
template <class F>
Eigen::VectorXd direction(int m, F f) {
  Eigen::VectorXd out(m);
  for (int k = 0; k < m; ++k) out(k) = f(double(k));
  return out;
}

// The residuals of a linearised extended fit: r with its projection on the directions removed.
Eigen::VectorXd once_fitted(const Eigen::VectorXd& r, const Eigen::MatrixXd& directions) {
  return r - directions * directions.colPivHouseholderQr().solve(r);
}
Eigen::MatrixXd with_direction(const Eigen::MatrixXd& J, const Eigen::VectorXd& s) {
  Eigen::MatrixXd out(J.rows(), J.cols() + 1);
  out << J, s;
  return out;
}

}  // namespace

TEST_CASE("diagnosis verdict: a planted direction raises an alarm, a copy of it drops out once it is taken, noise raises none", "[diagnosis][verdict]") {
  const int m = 30;
  const auto [J, noise] = made_up(m, 5);
  const Eigen::VectorXd planted = direction(m, [](double k) { return std::sin(k); });
  const Eigen::VectorXd other = direction(m, [](double k) { return std::cos(3.0 * k); });
  // The data: noise plus 1.5 units of the planted candidate along its direction (not in J's span).
  const Eigen::VectorXd r = noise - 1.5 * planted;
  const ugm::Screening s = screening_of(r, J, {other, planted, 2.0 * planted + 0.01 * other});
  const std::vector<ugm::MisfitSignature> signatures{quiet_signature("a", 0.4)};
  const ugm::AlarmFamily family = ugm::alarm_family(signatures, s);
  REQUIRE(family.members.size() == 5);
  CHECK(family.first_candidate == 2);
  CHECK(family.members[0].name == "a: the curve");
  CHECK(family.members[3].name == "candidate weakening v1: p1");
  CHECK(family.any());
  for (const auto& member : family.members) CHECK(member.p_holm >= member.p_value);
  const std::vector<std::size_t> alarmed = ugm::alarmed_candidates(s, family);
  REQUIRE(alarmed.size() == 2);  // the planted one and its near copy, not the unrelated one
  CHECK((alarmed.front() == 1 || alarmed.front() == 2));
  CHECK(s.scores[alarmed[0]].test.statistic >= s.scores[alarmed[1]].test.statistic);
  // Once the first is taken (its direction projected out), the copy explains nothing more.
  Eigen::MatrixXd with_cause(m, 3);
  with_cause << J, s.scores[alarmed.front()].sensitivity;
  CHECK(ugm::still_alarmed(s, r, with_cause, {alarmed.back(), 0}).empty());
  // With the planted part removed from the residuals too, nothing is alarmed either.
  CHECK(ugm::still_alarmed(s, noise, J, {0, 1, 2}).empty());

  // Pure noise: nothing named, and the verdict says so.
  const ugm::Screening quiet = screening_of(noise, J, {other, planted});
  const ugm::AlarmFamily none = ugm::alarm_family(signatures, quiet);
  CHECK(ugm::alarmed_candidates(quiet, none).empty());
  const ugm::DiagnosisVerdict v = ugm::diagnosis_verdict(none, signatures, {});
  CHECK(v.kind == "no misfit");
  CHECK(v.text.rfind("no misfit beyond the scatter", 0) == 0);
}

TEST_CASE("diagnosis verdict: of two confounded candidates, the one whose extension accounts for the other's alarm is the cause", "[diagnosis][verdict]") {
  const int m = 40;
  const auto [J, noise] = made_up(m, 11);
  const Eigen::VectorXd first = direction(m, [](double k) { return std::sin(k); });
  const Eigen::VectorXd own = direction(m, [](double k) { return std::cos(3.0 * k); });
  const Eigen::VectorXd unrelated = direction(m, [](double k) { return std::sin(5.0 * k + 1.0); });
  // The truth moves the residuals along `first` and a part of its own: the first candidate takes
  // a share of it (both soften the same curve), the true one all of it.
  const Eigen::VectorXd truth = first + 0.8 * own;
  const Eigen::VectorXd r = noise - 2.0 * truth;
  const ugm::Screening s = screening_of(r, J, {first, truth, unrelated});
  CHECK(s.scores[0].test.p_value < 1e-3);  // the first is alarmed on its own
  // Once the first is taken the truth still raises an alarm; once the truth is taken the first does not.
  CHECK_FALSE(ugm::accounts_for(s, once_fitted(r, with_direction(J, first)), with_direction(J, first), 1));
  CHECK(ugm::accounts_for(s, once_fitted(r, with_direction(J, truth)), with_direction(J, truth), 0));
  // Two near copies, one signature on these data: each accounts for the other.
  const Eigen::VectorXd copy = truth + 0.02 * unrelated;
  const ugm::Screening copies = screening_of(r, J, {truth, copy});
  CHECK(ugm::accounts_for(copies, once_fitted(r, with_direction(J, copy)), with_direction(J, copy), 0));
  CHECK(ugm::accounts_for(copies, once_fitted(r, with_direction(J, truth)), with_direction(J, truth), 1));
  // Two effects, each of its own: neither accounts for the other.
  const Eigen::VectorXd two = noise - 2.0 * first - 2.0 * unrelated;
  const ugm::Screening two_effects = screening_of(two, J, {first, truth, unrelated});
  CHECK_FALSE(ugm::accounts_for(two_effects, once_fitted(two, with_direction(J, first)), with_direction(J, first), 2));
  CHECK_FALSE(ugm::accounts_for(two_effects, once_fitted(two, with_direction(J, unrelated)), with_direction(J, unrelated), 0));

  // The standing of a rival from the two tests, both ways round.
  CHECK(ugm::rival_standing(true, false) == ugm::RivalStanding::the_cause);
  CHECK(ugm::rival_standing(false, true) == ugm::RivalStanding::accounted_for);
  CHECK(ugm::rival_standing(true, true) == ugm::RivalStanding::neither_accounts);
  CHECK(ugm::rival_standing(false, false) == ugm::RivalStanding::each_accounts);

  // The verdict names the one that accounts for the other, and says why the other is not the cause.
  const ugm::AlarmFamily family = family_of({"a: the curve", 0.3, 0.6}, {{"candidate contact base: mu_wall", 1e-8, 3e-8},
                                                                        {"candidate weakening size-dependent: beta", 1e-3, 2e-3}});
  const std::vector<ugm::MisfitSignature> signatures{quiet_signature("a", 0.3)};
  ugm::CauseSummary taken_first{"contact base: mu_wall", "mu_wall", 0.48, 0.48, 0.61, 53.7, 9.5, 20.7, 67.7, 30.0, 8.0, true, true};
  ugm::CauseSummary challenger{"weakening size-dependent: beta", "beta", 1.8, 1.0, 2.6, 53.7, 8.0, 22.0, 70.0, 30.0, 7.0, true, true};
  taken_first.accounted_for_by = challenger.label;
  const ugm::DiagnosisVerdict v = ugm::diagnosis_verdict(family, signatures, {taken_first, challenger}, {});
  CHECK(v.kind == "cause");
  CHECK(v.causes == std::vector<std::string>{"weakening size-dependent: beta"});
  CHECK(v.text.rfind("cause: weakening size-dependent: beta = 1.8 [1, 2.6]", 0) == 0);
  CHECK(v.text.find("contact base: mu_wall predicts better too (chi2 53.7 to 9.5), but weakening size-dependent: beta accounts for it") != std::string::npos);
  // Neither accounting for the other: no cause is named, both are given as alternatives.
  taken_first.accounted_for_by.clear();
  challenger.beside = taken_first.label;
  const ugm::DiagnosisVerdict both = ugm::diagnosis_verdict(family, signatures, {taken_first, challenger}, {challenger.label});
  CHECK(both.kind == "ambiguous");
  CHECK(both.causes.empty());
  CHECK(both.alternatives == std::vector<std::string>{"contact base: mu_wall", "weakening size-dependent: beta"});
  CHECK(both.text.rfind("a misfit that 2 candidates each explain, which these data cannot tell apart", 0) == 0);
  CHECK(both.text.find("contact base: mu_wall = 0.48 [0.48, 0.61]; held-out misfit (chi2) from 53.7 to 9.5") != std::string::npos);
  CHECK(both.text.find("; or weakening size-dependent: beta = 1.8 [1, 2.6]") != std::string::npos);
  CHECK(both.text.find("not refitted") == std::string::npos);  // refitted side by side, it is not listed as left unrefitted
  // Each accounting for the other: ambiguous too, and said so.
  challenger.each_accounts = true;
  const ugm::DiagnosisVerdict same = ugm::diagnosis_verdict(family, signatures, {taken_first, challenger}, {});
  CHECK(same.kind == "ambiguous");
  CHECK(same.text.find("each account for the other: once either is taken the other no longer raises an alarm") != std::string::npos);
  challenger.each_accounts = false;
  // One that predicts no better beside the cause leaves the cause standing.
  challenger.confirmed = false;
  const ugm::DiagnosisVerdict one = ugm::diagnosis_verdict(family, signatures, {taken_first, challenger}, {challenger.label});
  CHECK(one.kind == "cause");
  CHECK(one.causes == std::vector<std::string>{"contact base: mu_wall"});
  CHECK(one.alternatives.empty());
}

TEST_CASE("diagnosis verdict: two candidates that each leave the other alarmed are both causes when fitted together they predict better than each alone", "[diagnosis][verdict]") {
  const ugm::AlarmFamily family = family_of({"a: the sieves", 1e-9, 1e-8}, {{"candidate fragments split: next_sieve_share", 1e-9, 1e-8},
                                                                         {"candidate instrument miscalibrated: seating_offset_mm", 1e-4, 2e-4}});
  const std::vector<ugm::MisfitSignature> signatures{quiet_signature("a", 0.3)};
  ugm::CauseSummary first{"fragments split: next_sieve_share", "next_sieve_share", 0.27, 0.07, 0.46, 238.0, 110.0, 113.0, 230.0, 20.0, 19.0, true, true};
  ugm::CauseSummary second{"instrument miscalibrated: seating_offset_mm", "seating_offset_mm", 0.8, 0.2, 1.4, 240.0, 198.0, 30.0, 60.0, 20.0, 12.0, true, true};
  second.beside = first.label;  // each left the other alarmed
  ugm::JointSummary together;
  together.members = {{first.label, first.parameter, 0.267, 0.072, 0.462, 237.6, 164.0, 113.2, 230.4},
                      {second.label, second.parameter, 0.721, 0.11, 1.331, 197.6, 124.0, 74.6, 167.7}};
  together.chi2_before = 398.3, together.chi2_after = 73.6, together.gain_low = 215.9, together.gain_high = 433.4;
  REQUIRE(together.better_than_each());
  const ugm::DiagnosisVerdict both = ugm::diagnosis_verdict(family, signatures, {first, second}, {second.label}, together);
  CHECK(both.kind == "cause");
  CHECK(both.causes == std::vector<std::string>{first.label, second.label});
  CHECK(both.alternatives.empty());
  CHECK(both.text.rfind("causes acting together: fragments split: next_sieve_share = 0.267 [0.072, 0.462] and instrument miscalibrated: "
                        "seating_offset_mm = 0.721 [0.11, 1.331], fitted together; held-out misfit (chi2) from 398.3 to 73.6", 0) == 0);
  CHECK(both.text.find("better than either alone (fragments split: next_sieve_share alone 237.6 (gain 95 % [113.2, 230.4])") != std::string::npos);

  // Together no better than one of them alone (its gain's interval holds zero): still ambiguous, and said so.
  ugm::JointSummary no_better = together;
  no_better.members[0].gain_over_alone = 2.8, no_better.members[0].gain_low = -6.3, no_better.members[0].gain_high = 2.4;
  CHECK_FALSE(no_better.better_than_each());
  const ugm::DiagnosisVerdict either = ugm::diagnosis_verdict(family, signatures, {first, second}, {second.label}, no_better);
  CHECK(either.kind == "ambiguous");
  CHECK(either.causes.empty());
  CHECK(either.alternatives == std::vector<std::string>{first.label, second.label});
  CHECK(either.text.find("fitted together they predict no better than each alone (held-out chi2 73.6; fragments split: next_sieve_share alone 237.6 "
                         "(gain 95 % [-6.3, 2.4])") != std::string::npos);
  // Better than each alone but not than the base fit beyond the noise: not both causes.
  ugm::JointSummary within_noise = together;
  within_noise.gain_low = -1.0;
  CHECK_FALSE(within_noise.better_than_each());
  // Not fitted together, or stopped on a failed run: ambiguous, with the reason.
  ugm::JointSummary one_role = together;
  one_role.not_fitted = "both are variants of the weakening model, which takes one at a time";
  CHECK_FALSE(one_role.better_than_each());
  const ugm::DiagnosisVerdict unfitted = ugm::diagnosis_verdict(family, signatures, {first, second}, {second.label}, one_role);
  CHECK(unfitted.kind == "ambiguous");
  CHECK(unfitted.text.find("; not fitted together: both are variants of the weakening model, which takes one at a time") != std::string::npos);
  ugm::JointSummary failed = together;
  failed.failure = "a run was not quasi-static";
  CHECK_FALSE(failed.better_than_each());
  CHECK(ugm::diagnosis_verdict(family, signatures, {first, second}, {second.label}, failed).text.find("fitted together, not judged: a run was not quasi-static") !=
        std::string::npos);
}

TEST_CASE("diagnosis verdict: a cause only when it predicts the held-out data better than the seed noise", "[diagnosis][verdict]") {
  CHECK(ugm::predicts_better(12.0, 3.0));
  CHECK_FALSE(ugm::predicts_better(12.0, -1.0));  // better on average, within the noise
  CHECK_FALSE(ugm::predicts_better(-2.0, -5.0));
  ugm::AlarmFamily family;
  family.members.push_back({"a: the curve", 1e-6, 1e-5});
  family.first_candidate = 1;  // the curve is a signature group: an observable misses
  const std::vector<ugm::MisfitSignature> signatures{quiet_signature("a", 1e-6)};
  ugm::CauseSummary c{"weakening repeated: max_fractures", "max_fractures", 3.0, 2.0, 4.0, 40.0, 12.0, 20.0, 36.0, 9.0, 3.0, true, true};
  const ugm::DiagnosisVerdict cause = ugm::diagnosis_verdict(family, signatures, {c});
  CHECK(cause.kind == "cause");
  CHECK(cause.text.rfind("cause: weakening repeated: max_fractures = 3 [2, 4]; held-out misfit (chi2) from 40 to 12", 0) == 0);
  REQUIRE(cause.causes.size() == 1);
  c.confirmed = false;
  const ugm::DiagnosisVerdict unexplained = ugm::diagnosis_verdict(family, signatures, {c});
  CHECK(unexplained.kind == "unexplained");
  CHECK(unexplained.text.find("a misfit that no candidate explains; its signature:") == 0);
  CHECK(unexplained.text.find("predicts no better") != std::string::npos);
  c.held_out = false;
  CHECK(ugm::diagnosis_verdict(family, signatures, {c}).text.find("no experiment was held out") != std::string::npos);
  // Only a candidate's score alarmed, and its refit predicts no better: no observable misses, and
  // cross-validation does not bear the lean out, so no misfit (with a note of what did not hold up).
  ugm::AlarmFamily lean;
  lean.members.push_back({"a: the curve", 0.4, 0.8});
  lean.members.push_back({"candidate weakening repeated: max_fractures", 1e-4, 4e-3});
  lean.first_candidate = 1;
  c.held_out = true;
  const ugm::DiagnosisVerdict no_cause = ugm::diagnosis_verdict(lean, signatures, {c});
  CHECK(no_cause.kind == "no misfit");
  CHECK(no_cause.text.find("do not hold up on the held-out experiments (weakening repeated: max_fractures fits it") != std::string::npos);
  c.held_out = false;  // with nothing held out the lean cannot be judged: it stays an alarm
  CHECK(ugm::diagnosis_verdict(lean, signatures, {c}).kind == "unexplained");
  // A candidate the calibration set cannot estimate is not refitted (its value would come from the
  // held-out data that judge it): an alarm that stays unexplained, and the verdict says why.
  c.seen_by_calibration = false;
  const ugm::DiagnosisVerdict unseen = ugm::diagnosis_verdict(lean, signatures, {c});
  CHECK(unseen.kind == "unexplained");
  CHECK(unseen.text.find("weakening repeated: max_fractures cannot be estimated from the calibration set") != std::string::npos);
  CHECK(unseen.causes.empty());
}

TEST_CASE("diagnosis verdict: a candidate whose extended fit stopped on a failed run is never a cause, and the verdict says why", "[diagnosis][verdict]") {
  ugm::AlarmFamily lean;
  lean.members.push_back({"a: the curve", 0.4, 0.8});
  lean.members.push_back({"candidate weakening repeated: max_fractures", 1e-4, 4e-3});
  lean.first_candidate = 1;
  const std::vector<ugm::MisfitSignature> signatures{quiet_signature("a", 0.4)};
  // Held-out numbers that would confirm it, had its judgement finished: the failure rules.
  ugm::CauseSummary c{"weakening repeated: max_fractures", "max_fractures", 3.0, 2.0, 4.0, 40.0, 12.0, 20.0, 36.0, 9.0, 3.0, true, true};
  c.failure = "run 297 recorded as failed: not quasi-static";
  c.confirmed = false;
  c.held_out = false;
  const ugm::DiagnosisVerdict v = ugm::diagnosis_verdict(lean, signatures, {c});
  CHECK(v.kind == "unexplained");  // an alarm nothing judged: not "no misfit" either
  CHECK(v.causes.empty());
  CHECK(v.text.find("weakening repeated: max_fractures could not be judged (run 297 recorded as failed: not quasi-static): not confirmed") != std::string::npos);
}

TEST_CASE("a fit file's objective and record are read back as the fit wrote them, and a bad field is named", "[diagnosis][fit file]") {
  ugm::ObjectiveSpec spec;
  spec.level_fractions = {0.2, 0.5, 0.8};
  spec.max_level_kN = 12.5;
  spec.use_sieves = true;
  spec.sieve_floor_percent = 0.4;
  const ugm::ObjectiveSpec back = ugm::objective_spec_from_json(nlohmann::json::parse(spec.to_json().dump()), "f");
  CHECK(back.level_fractions == spec.level_fractions);
  REQUIRE(back.max_level_kN);
  CHECK(*back.max_level_kN == 12.5);
  CHECK(back.use_sieves);
  CHECK(back.sieve_floor_percent == 0.4);
  CHECK(back.to_json() == spec.to_json());
  CHECK_THROWS_WITH(ugm::objective_spec_from_json({{"level_fractions", {0.2, 1.5}}}, "fit.json: field 'objective_definition'"),
                    Catch::Contains("fit.json: field 'objective_definition'.level_fractions: expected fractions in (0, 1), got 1.5"));
  CHECK_THROWS_WITH(ugm::objective_spec_from_json({{"bg", "yes"}}, "w"), Catch::Contains("w.bg: expected true or false"));
  // A hand-made parameter file has no record of a fit to diagnose.
  CHECK_THROWS_WITH(ugm::fit_record_from_file(ugm::test::fixtures / "fit_handmade.json"), Catch::Contains("field 'fitted' missing"));
  // The head speed control's target: the default where a fit has none, a bad one named.
  CHECK(ugm::target_inertial_number_of_fit({{"objective", 1.0}}, "fit.json") == ugm::default_target_inertial_number);
  CHECK(ugm::target_inertial_number_of_fit({{"target_inertial_number", 2.75e-4}}, "fit.json") == 2.75e-4);
  for (const nlohmann::json& bad : {nlohmann::json(0.0), nlohmann::json(0.0009), nlohmann::json("fast")})
    CHECK_THROWS_WITH(ugm::target_inertial_number_of_fit({{"target_inertial_number", bad}}, "fit.json"),
                      Catch::Contains("fit.json: field 'target_inertial_number': expected an inertial number in (0, 0.0008], got " + bad.dump()));
}
