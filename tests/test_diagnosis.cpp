// `diagnose` end to end on small synthetic experiments of two gradations (calib/diagnosis.hpp):
// data recorded through a seating offset of 0.3 mm (the instrument candidate, planted in both
// experiments), a base fit of E and sigma_w on the equal spheres, and the diagnosis over them and
// the held-out graded mix names the offset, and nothing else, as the cause, with an interval that
// holds 0.3 and a better held-out prediction; likewise a planted fragment rule (next_sieve_share 0.4); the same data without their provenance get the same
// verdict from the recorded runs alone. A size exponent of strength (alpha 5.5) is found on two
// equal-sphere sizes fitted jointly and judged on a held-out load. Data the base model made get "no
// misfit beyond the scatter". Nothing tells the code what was planted.
//
// Measured when written (4 repetitions, K = 4): the base fit absorbs the offset into E (27.6 GPa
// for 45); the offset is refitted to 0.214 [0.109, 0.319] and the held-out chi2 falls from 31.6 to
// 12.4 (gain 95 % [8.1, 30.4]). Since 2026-12-21 the offset's value comes from the calibration
// set's rows alone (before, the held-out rows leaked into the value that predicted them):
// 0.161 [-0.017, 0.339], held-out chi2 from 31.8 to 16.8 (gain 95 % [8.6, 21.2]). Since 2026-12-22 the
// offset is searched with E and sigma_w (the record read at each point): it stays at 0.161, its interval
// the fit's, [-0.010, 0.333]; held-out chi2 from 31.3 to 15.6 (gain 95 % [8.7, 22.7]). With the roles swapped (fitted on the graded mix) the offset is
// named too, but the held-out equal spheres' seeds 1-4 break 16 % at the truth where the data's
// break 11 % (2.5 sd), so their Bg hides the better curve: 100 spheres are a noisy judge.

#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <functional>

#include "calib/diagnosis.hpp"
#include "calib/synthetic_lab.hpp"
#include "tests/failing_farm.hpp"
#include "tests/test_paths.hpp"

namespace fs = std::filesystem;

namespace {

// One packing cache for the diagnosis tests: they simulate the same specimens (seeds 1-4 and
// 101-104 of the two mini experiments); a packing depends on its key alone.
fs::path shared_cache() {
  const fs::path dir = fs::temp_directory_path() / "ugm_test_diagnosis_packings";
  fs::create_directories(dir);
  return dir;
}

ugm::FitRecord base_fit(const fs::path& dir, const std::vector<ugm::Experiment>& data, const ugm::RunOptions& run, int seeds = 4) {
  ugm::FitSpec spec;
  spec.fit = {"E_GPa", "sigma_w_MPa"};
  spec.start.set("sigma_w_MPa", 200.0);
  spec.seeds = seeds;
  spec.max_evals = 12;
  spec.run = run;
  const ugm::FitResult fit = ugm::run_fit(dir / "runs.sqlite", data, spec);
  std::ofstream(dir / "fit.json") << fit.json.dump(2);
  return ugm::fit_record_from_file(dir / "fit.json");
}

// The experiment.json of folder `from`, changed by `edit`, written into folder `to` (created).
void write_edited_definition(const fs::path& from, const fs::path& to, const std::function<void(nlohmann::ordered_json&)>& edit) {
  std::ifstream in(from / "experiment.json");
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(in);
  edit(j);
  fs::create_directories(to);
  std::ofstream(to / "experiment.json") << j.dump(2);
}

// The dataset as someone else might send it: the same measurements, no provenance.
fs::path without_provenance(const fs::path& dataset, const fs::path& out) {
  fs::create_directories(out);
  for (const auto& f : fs::directory_iterator(dataset)) fs::copy_file(f.path(), out / f.path().filename(), fs::copy_options::overwrite_existing);
  write_edited_definition(dataset, out, [](nlohmann::ordered_json& j) {
    REQUIRE(j.contains("provenance"));
    j.erase("provenance");
  });
  return out;
}

// A planted-effect test's data and base fit: both mini experiments made by `truth` (its repetitions,
// 4 or 8, sigma_w 200 MPa, the planted candidate set by the caller), the base model fitted on the
// equal spheres (or on both) with K = the repetitions, and a diagnosis spec over them with short refits.
struct PlantedCase {
  ugm::Experiment graded, spheres;
  ugm::FitRecord fit;
  ugm::DiagnosisSpec spec;
};
// `truth.run`'s head speed control is every run's, the fit's and the diagnosis's too.
enum class BaseFitOn { spheres, both };
PlantedCase planted_case(const fs::path& dir, ugm::SynthSpec truth, const fs::path& fixtures = ugm::test::fixtures,
                         BaseFitOn fit_on = BaseFitOn::spheres) {
  truth.parameters.set("sigma_w_MPa", 200.0);
  truth.run.cache_dir = shared_cache();
  for (const char* id : {"mini_graded", "mini_crush"}) ugm::synthesise(ugm::load_experiment((fixtures / id).string()), truth, dir / id);
  PlantedCase c{ugm::load_experiment((dir / "mini_graded").string()), ugm::load_experiment((dir / "mini_crush").string()), {}, {}};
  ugm::RunOptions run;
  run.cache_dir = shared_cache();
  run.target_inertial_number = truth.run.target_inertial_number;
  // The base model: the record read as it is.
  std::vector<ugm::Experiment> fitted{c.spheres};
  if (fit_on == BaseFitOn::both) fitted.push_back(c.graded);
  c.fit = base_fit(dir, fitted, run, static_cast<int>(truth.packing_seeds.size()));
  c.spec.run = run;
  c.spec.refit_max_evals = 10;
  return c;
}

// Copies of both mini fixtures loaded to another Pmax (a design with more fracture).
fs::path fixtures_loaded_to(const fs::path& dir, double pmax_kN) {
  for (const char* id : {"mini_graded", "mini_crush"})
    write_edited_definition(ugm::test::fixtures / id, dir / id, [&](nlohmann::ordered_json& j) { j["test"]["pmax_kN"] = pmax_kN; });
  return dir;
}

// The verdict of a planted-effect test: a cause, that candidate alone, its interval holding the
// planted value and its extended fit predicting the held-out data better; its confirmation.
const ugm::CandidateConfirmation& the_only_cause(const ugm::Diagnosis& d, const std::string& label, const std::string& parameter, double planted) {
  REQUIRE(d.verdict.kind == "cause");
  REQUIRE(d.verdict.causes == std::vector<std::string>{label});
  const auto cause = std::find_if(d.confirmations.begin(), d.confirmations.end(),
                                  [&](const ugm::CandidateConfirmation& c) { return c.candidate.parameter == parameter; });
  REQUIRE(cause != d.confirmations.end());
  CHECK(cause->low <= planted);
  CHECK(cause->high >= planted);
  CHECK(cause->predicts_better());
  return *cause;
}

}  // namespace

TEST_CASE("diagnose names a planted seating offset and nothing else, holds its value and predicts the held-out graded mix better", "[diagnosis][simulation]") {
  const fs::path dir = ugm::test::scratch("diagnosis_seating");
  ugm::SynthSpec truth = ugm::default_synth_spec(4);
  truth.parameters.instrument = "miscalibrated";
  truth.parameters.set("seating_offset_mm", 0.3);
  const auto [graded, spheres, fit, spec] = planted_case(dir, truth);
  const ugm::DiagnosisPlan plan = ugm::plan_diagnosis(dir / "runs.sqlite", fit, {graded, spheres}, spec);
  CHECK(plan.recorded >= 4);  // the fit's own K runs at its optimum
  CHECK(plan.runs == plan.points * 4 * 2);

  // First with every run of the extended model failing (its instrument is miscalibrated; no
  // screening run's is): the screening lands, the offset is named, and its judgement stops on the
  // failed run, which the diagnosis reports instead of ending there. Nothing is a cause. (The
  // offset alone is screened: the test's farm simulates one run at a time, and the runs it lands
  // are reused below.)
  ugm::test::FailingFarm extended_fails([](const ugm::FarmTask& t) { return t.parameters->instrument == "miscalibrated"; });
  ugm::DiagnosisSpec offset_alone = spec;
  offset_alone.candidates = {"seating_offset_mm"};
  const ugm::Diagnosis stopped = ugm::diagnose({dir / "runs.sqlite", &extended_fails}, fit, {graded, spheres}, offset_alone);
  INFO(stopped.verdict.text);
  REQUIRE(stopped.not_judged.size() == 1);
  CHECK(stopped.not_judged[0].rfind("instrument miscalibrated: seating_offset_mm: made to fail by the test", 0) == 0);
  CHECK(stopped.verdict.causes.empty());
  CHECK(stopped.verdict.kind != "cause");
  CHECK(stopped.verdict.text.find("seating_offset_mm could not be judged (made to fail by the test)") != std::string::npos);
  CHECK(stopped.confirmations.empty());

  // Then as it is: the screening's runs reused, the failed ones simulated anew.
  const ugm::Diagnosis d = ugm::diagnose(dir / "runs.sqlite", fit, {graded, spheres}, spec);
  INFO(d.verdict.text);
  CHECK(d.calibration == std::vector<std::string>{"mini_crush"});  // the fit's experiment first, whatever the order given
  CHECK(d.held_out == std::vector<std::string>{"mini_graded"});
  const ugm::CandidateConfirmation& cause = the_only_cause(d, "instrument miscalibrated: seating_offset_mm", "seating_offset_mm", 0.3);
  REQUIRE(cause.held_out.size() == 1);
  CHECK(cause.held_out[0].after.chi2 < cause.held_out[0].before.chi2);
  CHECK(cause.fit.best.instrument == "miscalibrated");  // the extended fit is a fit file of the extended model
  CHECK(d.runs_simulated > 0);

  // Without provenance: the same verdict, every run taken from the database.
  const ugm::Experiment graded_plain = ugm::load_experiment(without_provenance(dir / "mini_graded", dir / "plain" / "mini_graded").string());
  const ugm::Experiment spheres_plain = ugm::load_experiment(without_provenance(dir / "mini_crush", dir / "plain" / "mini_crush").string());
  const ugm::Diagnosis again = ugm::diagnose(dir / "runs.sqlite", fit, {graded_plain, spheres_plain}, spec);
  CHECK(again.verdict.kind == d.verdict.kind);
  CHECK(again.verdict.causes == d.verdict.causes);
  CHECK(again.verdict.text == d.verdict.text);
  CHECK(again.runs_simulated == 0);
}

TEST_CASE("diagnose names a planted fragment rule (a share of fragments one sieve further down) and nothing else, and holds its value", "[diagnosis][simulation]") {
  // Equal spheres show no fragment rule (their sieves are Bg); the graded mix's sieves do, so the
  // screening over both names it, and the held-out graded mix judges the refit. Measured when
  // written (the study's row, scripts/diagnosis_study.sh with FIT_ON=mini_crush): next_sieve_share
  // 0.345 [0.238, 0.452], held-out chi2 from 132 to 19 (gain 95 % [86, 140]); with the extended
  // fit's start from the calibration set's rows alone (2026-12-21): 0.403 [0.253, 0.553], from 134.1
  // to 19.1 (gain 95 % [95.3, 134.8]).
  const fs::path dir = ugm::test::scratch("diagnosis_fragments");
  ugm::SynthSpec truth = ugm::default_synth_spec(4);
  truth.parameters.fragments = "split";
  truth.parameters.set("next_sieve_share", 0.4);
  const auto [graded, spheres, fit, spec] = planted_case(dir, truth);
  const ugm::Diagnosis d = ugm::diagnose(dir / "runs.sqlite", fit, {graded, spheres}, spec);
  INFO(d.verdict.text);
  const ugm::CandidateConfirmation& cause = the_only_cause(d, "fragments split: next_sieve_share", "next_sieve_share", 0.4);
  CHECK(cause.fit.best.fragments == "split");
}

TEST_CASE("diagnose finds a planted seating offset and a planted fragment rule together: each leaves the other alarmed, and fitted together they hold both values and predict better than either alone", "[diagnosis][simulation]") {
  // Two defects at once, each with its own signature: the record's zero 1 mm off (the curve) and
  // fragments a sieve further down (the graded mix's sieves). Each alone predicts the held-out graded
  // mix better, and once either is taken the other still raises an alarm; before 2026-12-25 that was
  // only "ambiguous". Measured when written (this change on 2b7b7b4, the same data made by the
  // command line: these fixtures, seeds and K = 4): the fragment rule named first (LM 331), the
  // offset still alarmed once it is taken (LM 218) and the fragment rule once the offset is (LM 340);
  // together next_sieve_share = 0.267 [0.072, 0.462] and seating_offset_mm = 0.721 [0.11, 1.331];
  // held-out chi2 398 to 73.6, where the fragment rule alone gave 238 and the offset alone 198 (gains
  // over them [113, 230] and [74.6, 168]); nothing alarmed once both are taken. At an offset of 0.6
  // the pair is named too, but the offset comes out 0.334 [0.121, 0.548] (the base fit took part of it
  // into E); at 0.3 together they predict no better than the fragment rule alone (45.0 and 42.2), and
  // the verdict stays ambiguous.
  const fs::path dir = ugm::test::scratch("diagnosis_two_effects");
  ugm::SynthSpec truth = ugm::default_synth_spec(4);
  truth.parameters.instrument = "miscalibrated";
  truth.parameters.set("seating_offset_mm", 1.0);
  truth.parameters.fragments = "split";
  truth.parameters.set("next_sieve_share", 0.4);
  const auto [graded, spheres, fit, spec] = planted_case(dir, truth);
  const ugm::Diagnosis d = ugm::diagnose(dir / "runs.sqlite", fit, {graded, spheres}, spec);
  INFO(d.verdict.text);
  const std::string offset = "instrument miscalibrated: seating_offset_mm", rule = "fragments split: next_sieve_share";
  REQUIRE(d.verdict.kind == "cause");
  std::vector<std::string> causes = d.verdict.causes;
  std::sort(causes.begin(), causes.end());
  CHECK(causes == std::vector<std::string>{rule, offset});
  CHECK(d.verdict.text.rfind("causes acting together: ", 0) == 0);
  // Each alone predicted better, and each left the other alarmed.
  REQUIRE(d.confirmations.size() == 2);
  for (const ugm::CandidateConfirmation& c : d.confirmations) CHECK(c.predicts_better());
  CHECK(d.confirmations[1].beside == d.confirmations[0].candidate.label());
  CHECK_FALSE(d.confirmations[1].each_accounts);
  // Together: both values held, better than each alone, and nothing left once both are taken.
  REQUIRE(d.together.has_value());
  const ugm::JointSummary& both = d.together->summary;
  CHECK(both.better_than_each());
  REQUIRE(both.members.size() == 2);
  for (const ugm::JointSummary::Member& m : both.members) {
    const double planted = m.parameter == "seating_offset_mm" ? 1.0 : 0.4;
    CHECK(m.low <= planted);
    CHECK(m.high >= planted);
    CHECK(m.gain_low > 0.0);
  }
  CHECK(d.together->fit.best.instrument == "miscalibrated");
  CHECK(d.together->fit.best.fragments == "split");
  CHECK(d.still_alarmed.empty());
  CHECK(d.to_json()["fitted_together"]["better_than_each_alone"] == true);
}

TEST_CASE("diagnose names a planted repeated fracture and nothing else, and its profile over the counts holds the planted count", "[diagnosis][simulation][screening]") {
  // Particles that may fracture up to 5 times (the base: once), planted in both mini experiments
  // loaded to 24 kN (their own 16 kN fracture too few particles twice: at 8 x 8 the screening named
  // it, LM 12.5, and one linear step from the base said 1.85 +- 0.47). Every run's head speed is
  // controlled to I = 2.75e-4, half the default: at the default, repeated fracture of 100 spheres
  // cascades past the quasi-static limit on some seeds (I 0.00098-0.001001), and a failed run ends
  // the candidate's judgement. The count is estimated by its profile (calib/parameter_profile.hpp).
  // Measured when written (the study's row: FIXTURES at 24 kN, TARGET_INERTIAL_NUMBER=2.75e-4,
  // FIT_ON=mini_crush PLANTED=max_fractures scripts/diagnosis_study.sh OUT 0 4, 2026-12-23): the base
  // fit E 46.7, sigma_w 221 (45 and 200 made the data); max_fractures LM 27.6 (Holm 1.1e-6), the
  // fragment rule 17.5 (Holm 1.8e-4) and not alarmed once the cause is taken; the profile's chi2 21.3
  // at 1 and 5.62 at 2-5 alike (no particle of these runs fractures a third time, so 2-5 are one
  // model here): max_fractures = 2 [2, 5]; held-out chi2 from 13.8 to 4.07 (gain 95 % [3.3, 16.1]).
  // It replaced the screening test of a planted repeated fracture (test_candidate_screening.cpp),
  // whose checks it carries.
  const fs::path dir = ugm::test::scratch("diagnosis_repeated");
  ugm::SynthSpec truth = ugm::default_synth_spec(4);
  truth.parameters.weakening = "repeated";
  truth.parameters.set("max_fractures", 5.0);
  truth.run.target_inertial_number = 2.75e-4;
  const auto [graded, spheres, fit, spec] = planted_case(dir, truth, fixtures_loaded_to(dir / "fixtures", 24.0));
  CHECK(spec.run.target_inertial_number == 2.75e-4);
  const ugm::Diagnosis d = ugm::diagnose(dir / "runs.sqlite", fit, {graded, spheres}, spec);
  INFO(d.verdict.text);
  const auto best = std::max_element(d.screening.scores.begin(), d.screening.scores.end(),
                                     [](const ugm::CandidateScore& a, const ugm::CandidateScore& b) { return a.test.statistic < b.test.statistic; });
  REQUIRE(best != d.screening.scores.end());
  CHECK(best->candidate.parameter == "max_fractures");
  CHECK(best->test.step > 0.0);  // the one step points towards more fractures per particle
  CHECK(best->seeds_left_out.empty());  // every run quasi-static at this control
  CHECK(d.screening.base_points == 5);  // the fit and two points per fitted parameter
  const ugm::CandidateConfirmation& cause = the_only_cause(d, "weakening repeated: max_fractures", "max_fractures", 5.0);
  CHECK(cause.fit.best.weakening == "repeated");
  REQUIRE(cause.profile.has_value());
  const ugm::ParameterProfile& profile = *cause.profile;
  REQUIRE(profile.rows.size() == 5);  // the base count and every count of the search range above it
  CHECK(profile.rows.front().value == 1);
  CHECK(profile.rows.back().value == 5);
  for (const ugm::ParameterProfile::Row& r : profile.rows) CHECK(r.failed.empty());
  CHECK(profile.rows.front().chi2 - profile.rows[static_cast<std::size_t>(profile.best - 1)].chi2 > ugm::profile_chi2_95);  // the base count is ruled out
  CHECK(cause.value == profile.best);
  CHECK(cause.fit.best.value("max_fractures") == profile.best);
  CHECK(d.not_judged.empty());
}

TEST_CASE("diagnose finds no misfit beyond the scatter in data the base model made", "[diagnosis][simulation]") {
  const fs::path dir = ugm::test::scratch("diagnosis_null");
  ugm::SynthSpec truth = ugm::default_synth_spec(4);
  truth.parameters.set("sigma_w_MPa", 200.0);
  truth.run.cache_dir = shared_cache();
  truth.lab.noise_seed = 7;
  truth.strength_seeds = {301, 302, 303, 304};  // other specimens than the planted test's
  ugm::synthesise(ugm::load_experiment((ugm::test::fixtures / "mini_crush").string()), truth, dir / "mini_crush");
  const ugm::Experiment spheres = ugm::load_experiment((dir / "mini_crush").string());
  ugm::RunOptions run;
  run.cache_dir = shared_cache();
  const ugm::FitRecord fit = base_fit(dir, {spheres}, run);
  ugm::DiagnosisSpec spec;
  spec.run = run;
  const ugm::Diagnosis d = ugm::diagnose(dir / "runs.sqlite", fit, {spheres}, spec);
  INFO(d.to_json().dump(1).substr(0, 4000));
  CHECK(d.verdict.kind == "no misfit");
  CHECK(d.verdict.text.rfind("no misfit beyond the scatter", 0) == 0);
  CHECK(d.confirmations.empty());
  CHECK(d.alarms.members.size() == d.screening.scores.size() + 2);  // the curve and Bg (equal spheres: the sieves are Bg), then the candidates
}

TEST_CASE("diagnose names a planted compliance error on 8 repetitions and nothing else, holds its value, and its extended fit reads the record anew at each point", "[diagnosis][simulation][instrument]") {
  // The piston's displacement recorded through 0.08 mm/kN more machine compliance than the
  // experiment states (1.3 mm at the mini's 16 kN). On 4 repetitions and K = 4 it is not alarmed
  // (LM 6.36, Holm 0.08; results/diagnosis-power-study.md): the base fit takes it into a softer E
  // and specimens this small scatter too much to tell the two apart. On 8 and K = 8, the design of
  // this test, the study's row (REPETITIONS=8 FIT_ON=mini_crush scripts/diagnosis_study.sh OUT 0 8,
  // 2026-12-23) named it alone, LM 16.6 (Holm 0.00055; the next, the seating offset, 6.06, Holm
  // 0.15), refitted it to 0.061 [0.004, 0.100] with E and sigma_w (the base fit: E 22.1 GPa for 45)
  // and the held-out graded mix's chi2 fell from 27.0 to 13.4 (gain 95 % [2.0, 25.3]).
  // The extended fit searches the instrument's parameter with the base ones, each point reading
  // the record its own way: at its optimum the measured means sit dC P to the left of the
  // record's. `fit` itself refuses to fit an instrument parameter. (Before 2026-12-22 one
  // Gauss-Newton step stood: for this error it gave +0.041 +- 0.016, an interval without the truth.)
  const fs::path dir = ugm::test::scratch("diagnosis_compliance");
  ugm::SynthSpec truth = ugm::default_synth_spec(8);
  truth.parameters.instrument = "miscalibrated";
  truth.parameters.set("compliance_error_mm_per_kN", 0.08);
  const auto [graded, spheres, fit, spec] = planted_case(dir, truth);
  CHECK(fit.parameters.value("E_GPa") < 40.0);  // the base fit took the error into E (45 GPa made the data)
  const ugm::Diagnosis d = ugm::diagnose(dir / "runs.sqlite", fit, {graded, spheres}, spec);
  INFO(d.verdict.text);
  const ugm::CandidateConfirmation& cause = the_only_cause(d, "instrument miscalibrated: compliance_error_mm_per_kN", "compliance_error_mm_per_kN", 0.08);
  CHECK(cause.fit.best.instrument == "miscalibrated");
  CHECK(cause.fit.json["parameters"]["compliance_error_mm_per_kN"]["fitted"] == true);

  const ugm::MeasuredTargets& read = cause.fit.experiments.front().targets;
  const ugm::MeasuredTargets as_recorded = ugm::measured_targets(spheres, ugm::diagnosis_objective(fit, {spheres, graded}), 8);
  const std::size_t top = read.levels_N.size() - 1;
  CHECK(as_recorded.compression_mean_m[top] - read.compression_mean_m[top] ==
        Approx(1e-6 * cause.fit.best.value("compliance_error_mm_per_kN") * read.levels_N[top]).epsilon(1e-6));

  ugm::FitSpec refused;
  refused.fit = {"E_GPa", "sigma_w_MPa", "compliance_error_mm_per_kN"};
  refused.start = fit.parameters;
  refused.start.instrument = "miscalibrated";
  refused.run = spec.run;
  CHECK_THROWS_WITH(ugm::run_fit(dir / "runs.sqlite", spheres, refused), Catch::Contains("ugmcalib diagnose is to fit it"));
}

namespace {

// A copy of mini_crush of another sphere size, mass, load or mould height, as experiment `id`.
struct SpecimenDesign {
  std::string id;
  double diameter_mm, mass_g, pmax_kN;
  double mould_height_mm = 120.0;  // mini_crush's
};
// Two calibration experiments fitted jointly and one held out (other specimens).
struct JointDesign {
  SpecimenDesign first, second, held;
};

// The design of the size-effect tests: on 100 spheres of one size (or of 5.6-16 mm) a size effect
// reads as a change of sigma_w or cw, which the base fit takes (alpha 95 % absorbed,
// results/diagnosis-power-study.md). So the calibration set is two equal-sphere copies of
// mini_crush, 67 spheres of 14 mm (250 g, about twice as tall) and 196 of 8 mm, both loaded to
// 24 kN and fitted jointly (E and sigma_w, K = 8); the held-out experiment is the 8 mm spheres
// loaded to 32 kN. The study's rows: HELD_OUT=small:32 REPETITIONS=8 LARGE_MM=14 LARGE_MASS_G=250
// SMALL_MM=8 scripts/two_size_study.sh OUT 8 <planted>.
const JointDesign two_sizes{{"spheres_14mm", 14.0, 250.0, 24.0}, {"spheres_8mm", 8.0, 139.0, 24.0}, {"spheres_8mm_32kN", 8.0, 139.0, 32.0}};

// The design of the wall-friction test: one size at three heights. On one experiment, or on two
// sizes, the wall's friction reads as a change of E (results/diagnosis-power-study.md); on one size
// at two heights (10 mm spheres, 250 and 139 g in the 50 mm mould, H/D 1.9 and 1.05) it is the only
// alarm, but the calibration pair cannot pin it: E and mu_wall trade along a flat valley, and a
// held-out load at the same height is predicted as well by the base fit (chi2 12 on 11). Held out
// instead: a specimen taller than both (400 g in a 200 mm mould, H/D 3.1), where the base fit
// misses by far (Bg z -6.1, curve rms 52 %) and the truth does not (11 %).
const JointDesign two_heights{{"spheres_250g", 10.0, 250.0, 24.0}, {"spheres_139g", 10.0, 139.0, 24.0}, {"spheres_400g_tall", 10.0, 400.0, 24.0, 200.0}};

// `truth` (the planted candidate set by the caller) makes all three experiments of `design`: 8
// repetitions, sigma_w 200 MPa, every run at I = 2.75e-4; the held-out one from other specimens
// (packing seeds 111-118, strength seeds 211-218, noise seed 11). The base model (E and sigma_w)
// is fitted on the first two with K = 8.
struct JointCase {
  ugm::Experiment first, second, held;
  ugm::FitRecord fit;
  ugm::DiagnosisSpec spec;
};
JointCase joint_case(const fs::path& dir, ugm::SynthSpec truth, const JointDesign& design) {
  const auto copy = [&](const SpecimenDesign& s) {
    write_edited_definition(ugm::test::fixtures / "mini_crush", dir / "fixtures" / s.id, [&](nlohmann::ordered_json& j) {
      j["id"] = s.id;
      j["specimen"]["dem"]["diameter_mm"] = s.diameter_mm;
      j["specimen"]["mass_g"] = s.mass_g;
      j["test"]["pmax_kN"] = s.pmax_kN;
      j["mould"]["height_mm"] = s.mould_height_mm;
    });
    return ugm::load_experiment((dir / "fixtures" / s.id).string());
  };
  truth.parameters.set("sigma_w_MPa", 200.0);
  truth.run.cache_dir = shared_cache();
  truth.run.target_inertial_number = 2.75e-4;
  ugm::synthesise(copy(design.first), truth, dir / design.first.id);
  ugm::synthesise(copy(design.second), truth, dir / design.second.id);
  ugm::SynthSpec other_specimens = truth;
  for (std::size_t k = 0; k < other_specimens.packing_seeds.size(); ++k)
    other_specimens.packing_seeds[k] = 111 + k, other_specimens.strength_seeds[k] = 211 + k;
  other_specimens.lab.noise_seed = 11;
  ugm::synthesise(copy(design.held), other_specimens, dir / design.held.id);
  JointCase c{ugm::load_experiment((dir / design.first.id).string()), ugm::load_experiment((dir / design.second.id).string()),
              ugm::load_experiment((dir / design.held.id).string()), {}, {}};
  ugm::RunOptions run;
  run.cache_dir = shared_cache();
  run.target_inertial_number = truth.run.target_inertial_number;
  c.fit = base_fit(dir, {c.first, c.second}, run, static_cast<int>(truth.packing_seeds.size()));
  c.spec.run = run;
  c.spec.refit_max_evals = 10;
  return c;
}

// What the joint-design tests check of the diagnosis beyond its cause: the calibration set and
// the held-out experiment, which alone judges (the calibration experiments are not left out in turn).
void judged_on_the_held_out_experiment(const ugm::Diagnosis& d, const ugm::CandidateConfirmation& cause, const JointDesign& design) {
  const std::vector<std::string> calibration{design.first.id, design.second.id};
  CHECK(d.calibration == calibration);
  CHECK(d.held_out == std::vector<std::string>{design.held.id});
  REQUIRE(cause.held_out.size() == 1);
  CHECK(cause.held_out.front().experiment == design.held.id);
  CHECK(cause.held_out.front().fitted_on == calibration);
}

}  // namespace

TEST_CASE("diagnose names a planted size exponent of strength fitted on two sizes and nothing else, holds its value and predicts a held-out load better", "[diagnosis][simulation][size]") {
  // alpha = 5.5 planted (3: the base; inside its search range [0.5, 6]): the fracture odds of the
  // two sizes differ by about 1.75^2.5 = 4 times more than the base model lets them.
  // Measured when written (its base fit matched the study row's to every digit; the row,
  // 2026-12-24): the base fit E 39.3, sigma_w 311 MPa (200 made the data), Bg 10.8 % for 16.9 % on
  // the 14 mm spheres and 5.4 % for 2.8 % on the 8 mm ones; alpha LM 44.9 (Holm 2.7e-10), beta and
  // mu_wall alarmed too and not named once alpha is taken; alpha = 5.40 [4.47, 6]; the held-out chi2
  // from 30.1 to 3.62 (gain 95 % [1.7, 51.2]). On 4 x 4 the same design names alpha alone (LM 12.3)
  // and refits it to 5.56, but the held-out gain's interval holds zero; with nothing held out the
  // leave-one-out cannot judge it at all (a size exponent fitted on one size is a second strength
  // scale: the left-out size's chi2 went from 48.8 to 104).
  const fs::path dir = ugm::test::scratch("diagnosis_size_exponent");
  ugm::SynthSpec truth = ugm::default_synth_spec(8);
  truth.parameters.failure = "size-exponent";
  truth.parameters.set("alpha", 5.5);
  const auto [large, small, held, fit, spec] = joint_case(dir, truth, two_sizes);
  CHECK(fit.parameters.value("sigma_w_MPa") > 250.0);  // one strength for both sizes: the small spheres' pull it up
  const ugm::Diagnosis d = ugm::diagnose(dir / "runs.sqlite", fit, {large, small, held}, spec);
  INFO(d.verdict.text);
  const ugm::CandidateConfirmation& cause = the_only_cause(d, "failure size-exponent: alpha", "alpha", 5.5);
  CHECK(cause.low > 3.0);  // the base model's exponent is ruled out
  CHECK(cause.fit.best.failure == "size-exponent");
  judged_on_the_held_out_experiment(d, cause, two_sizes);
}

TEST_CASE("diagnose names a planted size-dependent weakening fitted on two sizes and nothing else, holds its value and predicts a held-out load better", "[diagnosis][simulation][size]") {
  // beta = -2 planted (0: the base): after fracture the 8 mm spheres keep Cw = 0.3 (8/13)^-2 = 0.79
  // of their stiffness, the 14 mm ones 0.26, where the base model gives both 0.3. On 10 and 7 mm
  // spheres (0.51 and 1, the cap) beta was not alarmed even at 8 x 8 (results/diagnosis-power-study.md):
  // the sizes here are further apart, and the held-out load breaks more of the small spheres.
  // Measured when written (the study's row, 2026-12-24): the base fit E 58.7 GPa (45 made the data),
  // sigma_w 204; beta LM 18.1 (Holm 0.00027), the compliance error alarmed too (9.96, Holm 0.019)
  // and not named once beta is taken; beta = -1.51 [-2.11, -0.91]; the held-out chi2 from 33.3 to
  // 3.68 (gain 95 % [4.2, 54.9]). A planted beta of +2 on the same design is taken for the wall's
  // friction instead (mu_wall = 0.45, with beta still alarmed beside it): both soften the curve.
  const fs::path dir = ugm::test::scratch("diagnosis_size_dependent_weakening");
  ugm::SynthSpec truth = ugm::default_synth_spec(8);
  truth.parameters.weakening = "size-dependent";
  truth.parameters.set("beta", -2.0);
  const auto [large, small, held, fit, spec] = joint_case(dir, truth, two_sizes);
  CHECK(fit.parameters.value("E_GPa") > 45.0);  // the stiffer small fragments read as a stiffer E
  const ugm::Diagnosis d = ugm::diagnose(dir / "runs.sqlite", fit, {large, small, held}, spec);
  INFO(d.verdict.text);
  const ugm::CandidateConfirmation& cause = the_only_cause(d, "weakening size-dependent: beta", "beta", -2.0);
  CHECK(cause.high < 0.0);  // the base model's beta = 0 is ruled out
  CHECK(cause.fit.best.weakening == "size-dependent");
  judged_on_the_held_out_experiment(d, cause, two_sizes);
}

TEST_CASE("with several calibration experiments and none held out, diagnose leaves each out in turn, both models refitted on the other", "[diagnosis][simulation]") {
  // The base model fitted on both mini experiments together, a seating offset planted: nothing is
  // held out, so each experiment is predicted by the base and the extended model both refitted on
  // the other alone (here by their Gauss-Newton steps, --refit-max-evals 0, to keep the test short).
  // Measured when written with refits of 10 evaluations: the offset named, 0.342, held-out chi2 from
  // 61.5 to 46.7, gain 95 % [-8.7, 38.4], so not a cause: the equal spheres, predicted from the
  // graded mix, are a noisy judge (100 spheres; see the seating test above).
  const fs::path dir = ugm::test::scratch("diagnosis_leave_one_out");
  ugm::SynthSpec truth = ugm::default_synth_spec(4);
  truth.parameters.instrument = "miscalibrated";
  truth.parameters.set("seating_offset_mm", 0.3);
  PlantedCase c = planted_case(dir, truth, ugm::test::fixtures, BaseFitOn::both);
  c.spec.refit_max_evals = 0;
  // The offset alone is screened (an instrument candidate costs no run): what this test is about is
  // the leaving out; the screening over every candidate is the other tests'. (With every candidate
  // it took 103 s of the suite.)
  c.spec.candidates = {"seating_offset_mm"};
  const ugm::Diagnosis d = ugm::diagnose(dir / "runs.sqlite", c.fit, {c.spheres, c.graded}, c.spec);
  INFO(d.verdict.text);
  CHECK(d.calibration == std::vector<std::string>{"mini_crush", "mini_graded"});
  CHECK(d.held_out.empty());
  CHECK(d.screening.scores.size() == 1);
  REQUIRE_FALSE(d.confirmations.empty());
  const ugm::CandidateConfirmation& named = d.confirmations.front();
  CHECK(named.candidate.parameter == "seating_offset_mm");
  REQUIRE(named.held_out.size() == 2);
  CHECK(named.held_out[0].experiment == "mini_crush");
  CHECK(named.held_out[0].fitted_on == std::vector<std::string>{"mini_graded"});
  CHECK(named.held_out[1].experiment == "mini_graded");
  CHECK(named.held_out[1].fitted_on == std::vector<std::string>{"mini_crush"});
  CHECK(named.held_out[1].chi2_gain > 0.0);  // the offset fitted on the equal spheres predicts the graded mix better
  CHECK(named.chi2_gain == Approx(named.held_out[0].chi2_gain + named.held_out[1].chi2_gain));
}

TEST_CASE("diagnose names a planted wall friction fitted on one size at two heights and nothing else, its profile holds the planted value, and it predicts a taller specimen better", "[diagnosis][simulation][wall]") {
  // mu_wall = 0.1 planted (0.7: the base): the wall carries less of the load, more reaches the
  // bottom of the tall specimen. Measured when written (this design's study row, 2026-12-24,
  // results/diagnosis-power-study.md): the base fit E 29.9 GPa (45 made the data), sigma_w 158 MPa
  // (200); mu_wall LM 61.1 (Holm 6.9e-14), the compliance error alarmed too (9.42, Holm 0.021) and
  // not named once mu_wall is taken, alpha and beta not alarmed. mu_wall's profile
  // (parameter_profile.hpp) is flat from 0 to 0.6 (chi2 8.65-11.7) and 27.1 at the base: 0.40
  // [0, 0.61]; the held-out chi2 from 76.0 to 41.8 (gain 95 % [7.4, 61.1]). A refit of 10
  // evaluations from there did not move (256 runs more), so the profile's steps stand here. At
  // 6 x 6 the design does not see it (LM 5.6). The extended fit from one Gauss-Newton step, before
  // the profile, stopped at 0.49 [0.37, 0.60].
  const fs::path dir = ugm::test::scratch("diagnosis_wall_friction");
  ugm::SynthSpec truth = ugm::default_synth_spec(8);
  truth.parameters.set("mu_wall", 0.1);
  auto [tall, short_one, held, fit, spec] = joint_case(dir, truth, two_heights);
  spec.refit_max_evals = 0;  // the profile's steps stand (above)
  CHECK(fit.parameters.value("E_GPa") < 40.0);  // the base fit reads the lower wall friction as a softer E
  const ugm::Diagnosis d = ugm::diagnose(dir / "runs.sqlite", fit, {tall, short_one, held}, spec);
  INFO(d.verdict.text);
  const ugm::CandidateConfirmation& cause = the_only_cause(d, "contact base: mu_wall", "mu_wall", 0.1);
  REQUIRE(cause.profile.has_value());
  CHECK(cause.profile->rows.size() == 8);  // 7 values over [0, 1.2] and the base value
  CHECK(cause.high < 0.7);  // the base model's wall friction is ruled out
  CHECK(cause.fit.best.value("mu_wall") == cause.value);
  judged_on_the_held_out_experiment(d, cause, two_heights);
}
