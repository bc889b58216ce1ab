#include "calib/diagnosis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

#include "calib/parameter_profile.hpp"
#include "calib/instrument_reading.hpp"
#include "calib/joint_objective.hpp"
#include "calib/run_database.hpp"
#include "calib/run_pool.hpp"
#include "calib/run_queries.hpp"
#include "calib/score_test.hpp"
#include "core/model_registry.hpp"
#include "core/number_text.hpp"

namespace ugm {

namespace {

int seeds_of(const FitRecord& fit, const DiagnosisSpec& spec) {
  if (spec.seeds < 0) throw std::invalid_argument("diagnosis: --seeds " + std::to_string(spec.seeds) + ": expected a whole number >= 2");
  const int K = spec.seeds > 0 ? spec.seeds : fit.seeds;
  // Every test's noise holds the seed scatter, and the held-out gain's interval is a jackknife over
  // the seeds: one seed has neither.
  if (K < 2)
    throw std::invalid_argument("diagnosis: " + std::to_string(K) + " seed pair" + (spec.seeds > 0 ? " (--seeds)" : " (the fit's; give --seeds)") +
                                ": at least 2 expected, since the seed scatter is part of every test's noise");
  return K;
}

// The candidates asked for, checked before anything runs.
std::vector<Candidate> chosen_candidates(const FitRecord& fit, const DiagnosisSpec& spec) {
  const std::vector<Candidate> all = builtin_candidates(fit.parameters, fit.fitted);
  if (spec.candidates.empty()) return all;
  std::vector<Candidate> out;
  for (const std::string& name : spec.candidates) {
    const auto c = std::find_if(all.begin(), all.end(), [&](const Candidate& k) { return k.parameter == name || k.variant == name; });
    if (c == all.end()) {
      std::string known;
      for (const Candidate& k : all) known += (known.empty() ? "" : ", ") + k.parameter;
      throw std::invalid_argument("--candidates: '" + name + "' is no candidate of this fit; expected one of " + known +
                                  " (a fitted parameter is no candidate)");
    }
    out.push_back(*c);
  }
  return out;
}

// The parameters whose uncertainty the signatures carry: those of the fit's covariance (empty
// without propagation). Each is carried by the central difference of the screening's base
// direction (the delta method, J C J^T), whose two points the screening simulates anyway: no run
// of its own. (Until 2026-12-21 by a +1 se point each, as `validate` does: two points more.)
std::vector<std::string> propagated(const FitRecord& fit, bool propagate) {
  return propagate ? fit.uncertainty.names : std::vector<std::string>{};
}

}  // namespace

std::vector<Experiment> order_for_diagnosis(const FitRecord& fit, const std::vector<Experiment>& experiments) {
  std::set<std::string> seen;
  for (const Experiment& e : experiments)
    if (!seen.insert(e.id).second) throw std::invalid_argument("--experiment " + e.id + " is given twice");
  std::vector<Experiment> out;
  for (const std::string& id : fit.experiments) {
    const auto e = std::find_if(experiments.begin(), experiments.end(), [&](const Experiment& x) { return x.id == id; });
    if (e == experiments.end())
      throw std::invalid_argument(fit.file.string() + " was fitted to " + id + ": give it with --experiment (the calibration set is screened too)");
    out.push_back(*e);
  }
  for (const Experiment& e : experiments)
    if (std::find(fit.experiments.begin(), fit.experiments.end(), e.id) == fit.experiments.end()) out.push_back(e);
  return out;
}

ObjectiveSpec diagnosis_objective(const FitRecord& fit, const std::vector<Experiment>& experiments) {
  ObjectiveSpec spec = fit.objective;
  for (const Experiment& e : experiments)
    for (const Repetition& r : e.repetitions)
      if (!measured_sieve_change_percent(r).empty()) spec.use_sieves = true;
  return spec;
}

std::string DiagnosisPlan::text() const {
  char line[400];
  const int to_run = runs - recorded;
  std::string time = estimated_s < 0 ? std::string("time unknown (no recorded run of every experiment to time it by)")
                                     : "about " + number_text(std::round(estimated_s / 60.0)) + " min";
  std::snprintf(line, sizeof line,
                "%d parameter points, %d DEM runs: %d recorded, %d to simulate, %s; then at most %d runs per extended fit of a named candidate",
                points, runs, recorded, to_run, time.c_str(), extended_fit_runs_at_most);
  return line;
}

namespace {

// Whether the confirmation leaves each calibration experiment out in turn: with several of them and
// nothing held out, the only way left to judge a candidate on data its fit did not see. Where
// experiments are held out they are the judge, and the calibration set is not left out as well
// (until 2026-12-24 it was): a parameter that only the calibration experiments together identify
// cannot be predicted from one of them. A size exponent fitted on 14 mm and 8 mm equal spheres
// jointly came out at 5.56 for the 5.5 planted, but fitted on either size alone it is a second
// strength scale, and its predictions of the other size made the leave-one-out chi2 worse (48.8 to
// 104.4); judged on a held-out load instead it is a cause (at 8 x 8: chi2 30.1 to 3.62,
// results/diagnosis-power-study.md). The leave-one-out also cost two refits per calibration experiment.
bool leaves_calibration_out(int calibration_experiments, int experiments) {
  return calibration_experiments >= 2 && experiments == calibration_experiments;
}

// Every parameter point the signatures and the screening evaluate, each once: known before anything
// runs, so that their runs go through one queue (run_pool.hpp) and the plan can count them.
std::vector<ModelParameters> diagnosis_points(const FitRecord& fit, const DiagnosisSpec& spec) {
  std::vector<ModelParameters> points = screening_points(fit.parameters, fit.fitted, chosen_candidates(fit, spec), spec.jacobian_step_relative);
  for (const std::string& name : propagated(fit, spec.propagate)) {  // among the screening's points already
    const auto [plus, minus] = base_direction_points(fit.parameters, name, spec.jacobian_step_relative);
    points.push_back(plus);
    points.push_back(minus);
  }
  std::set<MemoKey> distinct;
  std::vector<ModelParameters> unique;
  for (const ModelParameters& p : points)
    if (distinct.insert(memo_key(p)).second) unique.push_back(p);
  return unique;
}

// The runs of those points: every experiment, every point, K seed pairs (k, k).
std::vector<PoolTask> diagnosis_tasks(const std::vector<Experiment>& experiments, const std::vector<ModelParameters>& points, int K,
                                      const RunOptions& run) {
  std::vector<PoolTask> tasks;
  for (const Experiment& e : experiments)
    for (const ModelParameters& p : points)
      for (const SeedPair& pair : fit_seed_pairs(K)) {
        RunOptions o = run;
        o.packing_seed = pair.packing, o.strength_seed = pair.strength;
        tasks.push_back({&e, &p, o});
      }
  return tasks;
}

// The screening's rows of the given experiments: with several experiments each row is named "ID: ...",
// and the experiments come one after the other; with one, every row is its.
std::vector<Eigen::Index> rows_of(const std::vector<std::string>& names, const std::vector<std::string>& ids, std::size_t experiments) {
  std::vector<Eigen::Index> rows;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const bool ours = experiments == 1 || std::any_of(ids.begin(), ids.end(), [&](const std::string& id) { return names[k].rfind(id + ": ", 0) == 0; });
    if (ours) rows.push_back(static_cast<Eigen::Index>(k));
  }
  return rows;
}

int runs_at_once(const DiagnosisSpec& spec) {
  return std::max(1, spec.parallel_seeds > 0 ? spec.parallel_seeds : static_cast<int>(std::thread::hardware_concurrency()));
}

// One experiment's share of a held-out gain's interval pooled over experiments: their jackknife
// intervals are added in quadrature (one t, the same K).
double half_width_squared_of(const HeldOutComparison& h) { return std::pow(0.5 * (h.gain_high - h.gain_low), 2); }

}  // namespace

DiagnosisPlan plan_diagnosis(const RunPlace& database, const FitRecord& fit, const std::vector<Experiment>& given,
                             const DiagnosisSpec& spec) {
  const std::vector<Experiment> experiments = order_for_diagnosis(fit, given);
  const int K = seeds_of(fit, spec);
  const std::vector<ModelParameters> points = diagnosis_points(fit, spec);
  DiagnosisPlan plan;
  plan.points = static_cast<int>(points.size());
  RunDatabase db(database.file);
  // The runs go through one queue: the time is their summed typical wall over the runs at once.
  double core_seconds = 0.0;
  bool timed = true;
  std::map<std::string, std::optional<double>> wall_of;
  for (const PoolTask& t : diagnosis_tasks(experiments, points, K, spec.run)) {
    ++plan.runs;
    if (db.find_done(simulation_key(*t.experiment, *t.parameters, t.options))) {
      ++plan.recorded;
      continue;
    }
    auto [at, fresh] = wall_of.try_emplace(t.experiment->id);
    if (fresh) at->second = typical_wall_s(db, t.experiment->id);
    if (at->second) core_seconds += *at->second;
    else timed = false;
  }
  const int missing = plan.runs - plan.recorded;
  plan.estimated_s = timed ? core_seconds / std::max(1, std::min(runs_at_once(spec), missing)) : -1.0;
  const int calibration_experiments = static_cast<int>(fit.experiments.size());
  const int per_experiment = (spec.refit_max_evals + 1 + 2 * static_cast<int>(fit.fitted.size() + 1)) * K;
  plan.extended_fit_runs_at_most = per_experiment * calibration_experiments;
  // A profile: K runs per calibration experiment at each grid value and step, but the base value's
  // first (the fit's runs).
  int profiled_points = 0;
  for (const Candidate& c : chosen_candidates(fit, spec))
    if (is_profiled_parameter(c.parameter))
      if (const ParameterDeclaration* d = builtin_model_registry().find_parameter(c.parameter)) {
        const double base = fit.parameters.value(c.parameter);
        const std::size_t values = profile_grid(base, d->search_lower, d->search_upper, is_whole_number_parameter(c.parameter)).size();
        profiled_points = std::max(profiled_points, static_cast<int>(values) * profile_steps - 1);
      }
  plan.extended_fit_runs_at_most += profiled_points * K * calibration_experiments;
  // Leaving each calibration experiment out (only with nothing held out): two refits on the others
  // and two predictions of it.
  if (leaves_calibration_out(calibration_experiments, static_cast<int>(experiments.size())))
    plan.extended_fit_runs_at_most += calibration_experiments * (2 * per_experiment * (calibration_experiments - 1) + 2 * K);
  return plan;
}

bool CandidateConfirmation::predicts_better() const { return !held_out.empty() && ugm::predicts_better(chi2_gain, gain_low); }

nlohmann::ordered_json CandidateConfirmation::to_json() const {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const HeldOutComparison& h : held_out) rows.push_back(h.to_json());
  return {{"candidate", candidate.label()},
          {"parameter", candidate.parameter},
          {"value", value},
          {"ci95", {low, high}},
          {"interval_method", interval_method},
          {"profile", profile ? profile->to_json() : nlohmann::ordered_json(nullptr)},
          {"extended_fit_objective", fit.json.value("objective", 0.0)},
          {"extended_fit_chi2_per_dof", fit.json.value("chi2_per_dof", 0.0)},
          {"extended_fit_runs", fit.json.value("dem_runs", 0)},
          {"held_out", rows},
          {"held_out_chi2_gain", chi2_gain},
          {"held_out_chi2_gain_ci95", {gain_low, gain_high}},
          {"predicts_better", predicts_better()},
          {"accounted_for_by", accounted_for_by},
          {"confirmed_beside", beside},
          {"each_accounts_for_the_other", each_accounts}};
}

nlohmann::ordered_json JointConfirmation::to_json() const {
  nlohmann::ordered_json labels = nlohmann::ordered_json::array(), parameters = nlohmann::ordered_json::object(),
                         rows = nlohmann::ordered_json::array(), alone = nlohmann::ordered_json::object();
  for (const Candidate& c : candidates) labels.push_back(c.label());
  for (const JointSummary::Member& m : summary.members) {
    parameters[m.parameter] = {{"value", m.value}, {"ci95", {m.low, m.high}}};
    alone[m.label] = {{"held_out_chi2_alone", m.chi2_alone}, {"chi2_gain_over_it", m.gain_over_alone}, {"chi2_gain_over_it_ci95", {m.gain_low, m.gain_high}}};
  }
  for (const HeldOutComparison& h : held_out) rows.push_back(h.to_json());
  for (std::size_t i = 0; i < over_alone.size() && i < summary.members.size(); ++i) {
    nlohmann::ordered_json per = nlohmann::ordered_json::array();
    for (const HeldOutComparison& h : over_alone[i]) per.push_back(h.to_json());
    alone[summary.members[i].label]["held_out"] = per;
  }
  return {{"candidates", labels},
          {"not_fitted", summary.not_fitted},
          {"not_judged", summary.failure},
          {"parameters", parameters},
          {"extended_fit_objective", fit.json.value("objective", 0.0)},
          {"extended_fit_runs", fit.json.value("dem_runs", 0)},
          {"held_out", rows},
          {"held_out_chi2", {{"base", summary.chi2_before}, {"together", summary.chi2_after}}},
          {"held_out_chi2_gain_ci95", {summary.gain_low, summary.gain_high}},
          {"against_each_alone", alone},
          {"better_than_each_alone", summary.better_than_each()}};
}

nlohmann::ordered_json Diagnosis::to_json() const {
  nlohmann::ordered_json sig = nlohmann::ordered_json::array(), conf = nlohmann::ordered_json::array();
  for (const MisfitSignature& s : signatures) sig.push_back(s.to_json());
  for (const CandidateConfirmation& c : confirmations) conf.push_back(c.to_json());
  return {{"verdict", verdict.to_json()},
          {"calibration_set", calibration},
          {"held_out", held_out},
          {"signatures", sig},
          {"screening", screening.to_json()},
          {"alarms", alarms.to_json()},
          {"refitted", named},
          {"still_alarmed_after_the_cause", still_alarmed},
          {"accounted_for_by_the_cause_not_refitted", accounted_for_by_the_cause},
          {"named_but_not_seen_by_the_calibration_set", not_seen_by_calibration},
          {"named_but_not_judged", not_judged},
          {"confirmations", conf},
          {"fitted_together", together ? together->to_json() : nlohmann::ordered_json(nullptr)},
          {"runs_simulated", runs_simulated},
          {"runs_reused", runs_reused}};
}

Diagnosis diagnose(const RunPlace& database, const FitRecord& fit, const std::vector<Experiment>& given,
                   const DiagnosisSpec& spec, const std::function<void(const std::string&)>& progress) {
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  const std::vector<Experiment> experiments = order_for_diagnosis(fit, given);
  const int K = seeds_of(fit, spec);
  const std::vector<Candidate> candidates = chosen_candidates(fit, spec);
  const ObjectiveSpec objective_spec = diagnosis_objective(fit, experiments);
  Diagnosis out;
  const std::size_t n_calibration = fit.experiments.size();
  for (std::size_t e = 0; e < experiments.size(); ++e) (e < n_calibration ? out.calibration : out.held_out).push_back(experiments[e].id);

  JointObjective objective(database, experiments, objective_spec, fit.parameters, K, spec.run, spec.parallel_seeds);
  std::set<std::int64_t> simulated_by_the_queue;  // read back as recorded by the points, but simulated by this diagnosis
  auto landed = [&](const SeedRuns& runs) {
    int ours = 0;
    for (std::int64_t id : runs.run_ids) ours += static_cast<int>(simulated_by_the_queue.erase(id));
    out.runs_simulated += runs.simulated + ours, out.runs_reused += runs.reused - ours;
    out.run_ids.insert(out.run_ids.end(), runs.run_ids.begin(), runs.run_ids.end());
  };
  auto point_label = [&](const std::string& what) {
    say(what + ": " + std::to_string(K) + " seeds on each of " + std::to_string(experiments.size()) + " experiments (" +
        std::to_string(out.runs_simulated) + " runs simulated, " + std::to_string(out.runs_reused) + " reused so far)");
  };

  // 0. Every run the signatures and the screening will ask for, through one queue: a point's runs
  // would otherwise wait for their slowest seed. A run that fails here (the rate check) is met again
  // by the point that asks for it, which handles it (the seed pairs that ran at both points).
  {
    const std::vector<ModelParameters> points = diagnosis_points(fit, spec);
    const std::vector<PoolTask> tasks = diagnosis_tasks(experiments, points, K, spec.run);
    const auto started = std::chrono::steady_clock::now();
    int count = 0;
    say("simulating the runs of " + std::to_string(points.size()) + " parameter points through one queue");
    auto heard = [&](std::size_t i, const RecordedRun& r) {
      ++count;
      if (r.reused) return;
      simulated_by_the_queue.insert(r.run_id);
      const double minutes = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() / 60.0;
      char line[240];
      std::snprintf(line, sizeof line, "  %s, seed (%llu, %llu), point %zu of %zu: simulated in %.0f s (Bg %.2f %%); %d of %zu runs landed, %.1f min so far",
                    tasks[i].experiment->id.c_str(), static_cast<unsigned long long>(tasks[i].options.packing_seed),
                    static_cast<unsigned long long>(tasks[i].options.strength_seed), i % (points.size() * K) / K + 1, points.size(),
                    r.result.wall_s, r.result.bg_percent, count, tasks.size(), minutes);
      say(line);
    };
    try {
      const PoolOutcome pooled = simulate_pooled(database, tasks, spec.parallel_seeds, heard);
      if (pooled.failed > 0) say("  " + std::to_string(pooled.failed) + " run(s) failed; their points take the seed pairs that ran");
    } catch (const std::runtime_error& failed) {  // a farm throws a failed run once its runs in flight have landed
      say(std::string("  a run failed in the queue (") + failed.what() + "); the points simulate what is left");
    }
  }

  // 1. Signatures at the fit, with the fit's uncertainty carried by the central differences of the
  // screening's base directions (the same seeds, the same points).
  point_label("the fit");
  const JointObjective::Point& base = objective.evaluate(fit.parameters, landed, /*pool_seed_scatter=*/true);
  std::vector<std::vector<ParameterShift>> shifts(experiments.size());
  for (const std::string& name : propagated(fit, spec.propagate)) {
    const auto [plus, minus] = base_direction_points(fit.parameters, name, spec.jacobian_step_relative);
    point_label(name + " +- its Jacobian step");
    const JointObjective::Point& ahead = objective.evaluate(plus, landed);
    const JointObjective::Point& behind = objective.evaluate(minus, landed);
    for (std::size_t e = 0; e < experiments.size(); ++e)
      shifts[e].push_back({name, plus.value(name) - minus.value(name), ahead.runs[e].runs, behind.runs[e].runs});
  }
  const Eigen::MatrixXd covariance = spec.propagate ? fit.uncertainty.covariance : Eigen::MatrixXd(0, 0);
  for (std::size_t e = 0; e < experiments.size(); ++e) {
    out.signatures.push_back(misfit_signature(as_read_by(experiments[e], fit.parameters), objective_spec, base.runs[e].runs, shifts[e], covariance));
    say(out.signatures.back().verdict());
  }

  // 2. The screening over every experiment given.
  say("screening " + std::to_string(candidates.size()) + " candidates");
  out.screening = screen_candidates(objective, fit.parameters, fit.fitted, candidates, spec.jacobian_step_relative, landed);
  for (const CandidateScore& c : out.screening.scores)
    say("  " + c.candidate.label() + (c.not_screened.empty() ? "" : ": not screened (" + c.not_screened + ")") + ": LM " + number_text(std::round(c.test.statistic * 100) / 100) + ", p " +
        number_text(std::round(c.test.p_value * 1000) / 1000) + ", " + number_text(std::round(c.test.absorbed_share * 1000) / 10) + " % absorbed" +
        (c.seeds_left_out.empty() ? "" : " (" + std::to_string(c.seeds_left_out.size()) + " seed pair(s) left out of its derivative: a run failed)"));
  out.alarms = alarm_family(out.signatures, out.screening);
  std::vector<std::size_t> queue = alarmed_candidates(out.screening, out.alarms);
  const std::vector<std::size_t> alarmed = queue;

  // 3. Each named candidate refitted on the calibration set and judged on the held-out experiments.
  std::vector<Experiment> calibration(experiments.begin(), experiments.begin() + static_cast<std::ptrdiff_t>(n_calibration));
  std::vector<CauseSummary> summaries;
  int refits = 0;
  std::optional<JointObjective> calibration_objective;  // the calibration set alone: a count's profile must not see the held-out data
  auto extended_fit_spec = [&]() {
    FitSpec fs;
    fs.fit = fit.fitted;
    fs.search_instrument = true;  // the record read at each point: an extended fit's own instrument parameter, or one a fit given to diagnose found
    fs.seeds = K;
    fs.objective = objective_spec;
    fs.run = spec.run;
    fs.parallel_seeds = spec.parallel_seeds;
    fs.max_evals = spec.refit_max_evals;
    fs.jacobian_step_relative = spec.jacobian_step_relative;
    return fs;
  };
  // Refits one candidate on the calibration set and judges it on the held-out experiments (its
  // summary and confirmation recorded); returns its extended fit when it predicts better.
  auto account = [&](const FitResult& f) {  // a fit's runs linked to the diagnosis
    out.runs_simulated += f.runs_simulated, out.runs_reused += f.runs_reused;
    for (const auto& id : f.json["run_ids"]) out.run_ids.push_back(id.get<std::int64_t>());
  };
  auto refit_and_judge = [&](const std::size_t index) -> std::optional<ModelParameters> {
    ++refits;
    const CandidateScore& score = out.screening.scores[index];
    const Candidate& c = score.candidate;
    CandidateConfirmation conf;
    conf.candidate = c;
    const ParameterDeclaration* d = builtin_model_registry().find_parameter(c.parameter);
    const double base_value = fit.parameters.value(c.parameter);
    // A failed run (not quasi-static) stops this candidate's judgement: it is reported, never a cause.
    auto not_judged = [&](const std::string& why) {
      say("  " + c.label() + ": not judged: " + why);
      CauseSummary s{c.label(), c.parameter, base_value, d->search_lower, d->search_upper};
      s.failure = why;
      summaries.push_back(s);
      out.not_judged.push_back(c.label() + ": " + why);
    };
    // The extended fit must not see the held-out experiments, so everything it starts from comes from
    // the calibration set's rows alone: one Gauss-Newton step of the base parameters and the
    // candidate's together from the screening's derivatives (no new run), r + [J s] delta = 0 in least
    // squares. (Until 2026-12-21 from every experiment's rows: the held-out data then leaked into the
    // value that predicted them.) A left-out refit below takes its step from the others' rows.
    auto step_start = [&](const std::vector<Eigen::Index>& rows, bool with_candidate) {
      const Eigen::VectorXd r = out.screening.residuals(rows);
      const Eigen::MatrixXd J = out.screening.base_directions(rows, Eigen::all);
      Eigen::MatrixXd A(static_cast<Eigen::Index>(rows.size()), J.cols() + (with_candidate ? 1 : 0));
      if (with_candidate) A << J, score.sensitivity(rows);
      else A << J;
      const Eigen::VectorXd delta = A.completeOrthogonalDecomposition().solve(-r);
      ModelParameters p = stepped_within_bounds(with_candidate ? with_candidate_variant(fit.parameters, c) : fit.parameters, fit.parameters,
                                                fit.fitted, delta);
      if (with_candidate) {
        double v = std::clamp(base_value + delta(delta.size() - 1), d->search_lower, d->search_upper);
        // A count cannot be searched continuously: it is held at the step's rounding.
        if (is_whole_number_parameter(c.parameter)) v = std::clamp(std::round(v), d->physical.lower + 1.0, d->search_upper);
        p.set(c.parameter, v);
      }
      return p;
    };
    const std::vector<Eigen::Index> calibration_row_set = rows_of(out.screening.residual_names, out.calibration, experiments.size());
    const ScoreTest on_calibration = score_test(out.screening.residuals(calibration_row_set),
                                                out.screening.base_directions(calibration_row_set, Eigen::all),
                                                score.sensitivity(calibration_row_set));
    if (on_calibration.information == 0.0) {
      // The calibration set cannot estimate the candidate's parameter: its experiments do not move
      // with it (a size effect on spheres of the reference size), or only as a refit of the base
      // parameters would. An extended fit there would keep its start, so nothing is refitted.
      say("named: " + c.label() + "; not refitted: the calibration set cannot estimate " + c.parameter +
          " (it does not move with it beyond what the base parameters absorb)");
      CauseSummary s{c.label(), c.parameter, base_value, d->search_lower, d->search_upper};
      s.seen_by_calibration = false;
      summaries.push_back(s);
      out.not_seen_by_calibration.push_back(c.label());
      --refits;  // nothing was fitted: it does not take a refit's place
      return std::nullopt;
    }
    out.named.push_back(c.label());
    say("named: " + c.label() + "; refitting it with " + nlohmann::json(fit.fitted).dump() + " on the calibration set");
    ModelParameters start = step_start(calibration_row_set, true);
    FitSpec fs = extended_fit_spec();
    const bool whole_number = is_whole_number_parameter(c.parameter);
    if (is_profiled_parameter(c.parameter)) {
      // One linear step from the base undershoots a saturating effect (a count) and stops short on a
      // curved valley (mu_wall with E): the parameter's profile on the calibration set
      // (parameter_profile.hpp), then the refit from its best value. (Until 2026-12-23 a count was
      // the step's rounding, its interval the linear one widened: [1, 3] for a planted 5; until
      // 2026-12-24 mu_wall was stepped and searched: 0.49 [0.37, 0.60] for a planted 0.1.)
      const std::vector<double> grid = profile_grid(base_value, d->search_lower, d->search_upper, whole_number);
      say("profiling " + c.parameter + " over " + std::to_string(grid.size()) + " values " + number_text(grid.front()) + "-" + number_text(grid.back()) +
          " on the calibration set");
      try {
        if (!calibration_objective) {
          calibration_objective.emplace(database, calibration, objective_spec, fit.parameters, K, spec.run, spec.parallel_seeds);
          calibration_objective->evaluate(fit.parameters, landed, /*pool_seed_scatter=*/true);
        }
        conf.profile = profile_parameter(*calibration_objective, with_candidate_variant(fit.parameters, c), c.parameter, grid, fit.fitted,
                                         out.screening.base_directions(calibration_row_set, Eigen::all), landed);
      } catch (const std::runtime_error& failed) {
        not_judged(failed.what());
        return std::nullopt;
      }
      for (const ParameterProfile::Row& r : conf.profile->rows)
        say("  " + c.parameter + " = " + number_text(r.value) + ": chi2 " + (r.failed.empty() ? number_text(std::round(r.chi2 * 100) / 100) : "not evaluated (" + r.failed + ")"));
      start = conf.profile->start;
      conf.value = conf.profile->best;
      conf.low = conf.profile->low, conf.high = conf.profile->high;
      if (whole_number) {
        // A count cannot be searched continuously: the base parameters are refitted at the best.
        conf.interval_method = "a whole number: its profile over the counts on the calibration set (at each, two Gauss-Newton steps of the base parameters), the counts within chi2 3.84 of the best; the base parameters refitted at the best";
      } else {
        fs.fit.push_back(c.parameter);
        conf.interval_method = "its profile on the calibration set (at each grid value, two Gauss-Newton steps of the base parameters), where chi2 is within 3.84 of the best; the extended fit searched from the best grid value";
      }
    } else {
      // Searched with the base parameters. An instrument's parameter too: each point reads the record
      // its own way (no run of its own). Until 2026-12-22 an instrument's step value stood and only
      // the base parameters were refitted under it: where the base fit had taken most of the error
      // into E (a compliance error), one linear step from there gave back half of it.
      fs.fit.push_back(c.parameter);
      conf.interval_method = c.role == "instrument"
                                 ? "the extended fit's linearised 95 % interval (the record read again at each value of the instrument's parameter)"
                                 : "the extended fit's linearised 95 % interval";
    }
    fs.start = start;
    double half_width_squared = 0.0;  // the experiments' jackknife intervals added in quadrature (one t, the same K)
    // A run that fails (not quasi-static: a fracture cascade the head speed control could not hold)
    // stops this candidate's judgement, not the diagnosis: hours of screening stand, the report says
    // what was not judged and why, and the verdict cannot take it as a cause. (Until 2026-12-23 such
    // a run in an extended fit ended the whole diagnosis with nothing written.) The runs of an
    // extended fit that stopped are recorded, but not linked to the diagnosis study.
    try {
      conf.fit = run_fit(database, calibration, fs);
      account(conf.fit);
      const bool candidate_searched = std::find(fs.fit.begin(), fs.fit.end(), c.parameter) != fs.fit.end();
      if (candidate_searched) {
        const auto& row = conf.fit.json["parameters"][c.parameter];
        conf.value = row["value"].get<double>();
        if (conf.profile) {
          // The profile's interval stands (the linearised one is too narrow along a curved valley);
          // where the search went beyond it, the profile's steps were off there, and the interval
          // is widened to hold the searched value.
          conf.low = std::min(conf.low, conf.value), conf.high = std::max(conf.high, conf.value);
        } else if (row["ci95"].is_array()) {
          conf.low = row["ci95"][0].get<double>(), conf.high = row["ci95"][1].get<double>();
        } else {
          conf.low = d->search_lower, conf.high = d->search_upper;
          conf.interval_method = "not identifiable from the calibration set: its whole search range (the extended fit could not tell it from the base parameters)";
        }
      }
      for (std::size_t e = n_calibration; e < experiments.size(); ++e) {
        say("predicting " + experiments[e].id + " with the extended fit");
        SeedRuns after = simulate_seed_pairs(database, experiments[e], conf.fit.best, fit_seed_pairs(K), spec.run, spec.parallel_seeds);
        landed(after);
        conf.held_out.push_back(compare_held_out(as_read_by(experiments[e], fit.parameters), as_read_by(experiments[e], conf.fit.best),
                                                 objective_spec, base.runs[e].runs, after.runs, out.calibration));
        const HeldOutComparison& h = conf.held_out.back();
        conf.chi2_gain += h.chi2_gain;
        half_width_squared += half_width_squared_of(h);
      }
      // Leave one out within the calibration set (a fit on several experiments, nothing held out):
      // each of its experiments is predicted by the base and the extended model both refitted on the
      // others, each from one Gauss-Newton step on the others' rows, so that neither side has seen it.
      if (leaves_calibration_out(static_cast<int>(n_calibration), static_cast<int>(experiments.size()))) {
        for (std::size_t left = 0; left < n_calibration; ++left) {
          std::vector<Experiment> others;
          std::vector<std::string> other_ids;
          for (std::size_t e = 0; e < n_calibration; ++e)
            if (e != left) others.push_back(experiments[e]), other_ids.push_back(experiments[e].id);
          const std::vector<Eigen::Index> rows = rows_of(out.screening.residual_names, other_ids, experiments.size());
          FitSpec base_spec = fs, extended_spec = fs;
          base_spec.fit = fit.fitted;
          base_spec.start = step_start(rows, false);
          extended_spec.start = step_start(rows, true);
          say("leaving " + experiments[left].id + " out: the base and the extended model refitted on " + nlohmann::json(other_ids).dump());
          const FitResult base_without = run_fit(database, others, base_spec);
          account(base_without);
          const FitResult extended_without = run_fit(database, others, extended_spec);
          account(extended_without);
          say("predicting " + experiments[left].id + " with both");
          SeedRuns before = simulate_seed_pairs(database, experiments[left], base_without.best, fit_seed_pairs(K), spec.run, spec.parallel_seeds);
          landed(before);
          SeedRuns after = simulate_seed_pairs(database, experiments[left], extended_without.best, fit_seed_pairs(K), spec.run, spec.parallel_seeds);
          landed(after);
          conf.held_out.push_back(compare_held_out(as_read_by(experiments[left], base_without.best), as_read_by(experiments[left], extended_without.best),
                                                   objective_spec, before.runs, after.runs, other_ids));
          const HeldOutComparison& h = conf.held_out.back();
          conf.chi2_gain += h.chi2_gain;
          half_width_squared += half_width_squared_of(h);
        }
      }
    } catch (const std::runtime_error& failed) {
      not_judged(failed.what());
      return std::nullopt;
    }
    conf.gain_low = conf.chi2_gain - std::sqrt(half_width_squared), conf.gain_high = conf.chi2_gain + std::sqrt(half_width_squared);
    CauseSummary s{c.label(), c.parameter, conf.value, conf.low, conf.high};
    for (const HeldOutComparison& h : conf.held_out) {
      s.chi2_before += h.before.chi2, s.chi2_after += h.after.chi2;
      s.curve_rms_before = std::max(s.curve_rms_before, h.before.curve_rms_percent);
      s.curve_rms_after = std::max(s.curve_rms_after, h.after.curve_rms_percent);
    }
    s.gain_low = conf.gain_low, s.gain_high = conf.gain_high;
    s.held_out = !conf.held_out.empty();
    s.confirmed = conf.predicts_better();
    summaries.push_back(s);
    say(std::string("  ") + (s.confirmed ? "predicts better" : "predicts no better") + ": held-out chi2 " + number_text(s.chi2_before) + " -> " +
        number_text(s.chi2_after));
    const bool cause = s.confirmed;
    const ModelParameters extended = conf.fit.best;
    out.confirmations.push_back(std::move(conf));
    if (!cause) return std::nullopt;
    return extended;
  };
  // Every experiment's residuals at the extended fit of candidates taken (runs recorded by its fit and
  // its predictions), with the base directions and theirs: what is left once they are taken.
  auto once_taken = [&](const std::vector<std::size_t>& taken, const ModelParameters& extended) {
    std::optional<JointObjective> reread;  // an instrument cause reads the record anew
    for (std::size_t index : taken)
      if (out.screening.scores[index].candidate.role == "instrument" && !reread) reread.emplace(objective.read_as(extended));
    const Residuals& at_extended = (reread ? *reread : objective).evaluate(extended, landed, reread.has_value()).residuals;
    const Eigen::Index base_columns = out.screening.base_directions.cols();
    Eigen::MatrixXd J(out.screening.base_directions.rows(), base_columns + static_cast<Eigen::Index>(taken.size()));
    J.leftCols(base_columns) = out.screening.base_directions;
    for (std::size_t k = 0; k < taken.size(); ++k) J.col(base_columns + static_cast<Eigen::Index>(k)) = out.screening.scores[taken[k]].sensitivity;
    const Eigen::VectorXd r = Eigen::Map<const Eigen::VectorXd>(at_extended.values.data(), static_cast<Eigen::Index>(at_extended.values.size()));
    return std::make_pair(r, J);
  };
  auto summary_of = [&](std::size_t index) -> CauseSummary& {
    const std::string label = out.screening.scores[index].candidate.label();
    return *std::find_if(summaries.begin(), summaries.end(), [&](const CauseSummary& s) { return s.label == label; });
  };
  auto confirmation_of = [&](std::size_t index) -> CandidateConfirmation& {
    const std::string label = out.screening.scores[index].candidate.label();
    return *std::find_if(out.confirmations.begin(), out.confirmations.end(), [&](const CandidateConfirmation& c) { return c.candidate.label() == label; });
  };
  // A rival's standing goes on both of its records, the summary the verdict reads and the
  // confirmation the report and the JSON show.
  auto set_standing = [&](std::size_t index, const std::string& accounted_for_by, const std::string& beside, bool each_accounts) {
    CauseSummary& s = summary_of(index);
    CandidateConfirmation& c = confirmation_of(index);
    s.accounted_for_by = c.accounted_for_by = accounted_for_by;
    s.beside = c.beside = beside;
    s.each_accounts = c.each_accounts = each_accounts;
  };
  // Two confirmed candidates that each leave the other alarmed may both act (two defects at once,
  // each with its own signature): their extensions fitted together on the calibration set, from the
  // first's extended fit with the second's variant added at its own fit's value (a count held
  // there), and judged on the held-out experiments against the base fit and against each alone, on
  // the same seeds. Only where experiments are held out: a leave-one-out of the pair would take two
  // refits more per calibration experiment. (Until 2026-12-25 such a pair was only called
  // ambiguous: a seating offset and a fragment rule planted together were "cannot tell apart".)
  auto refit_together = [&](const std::size_t first, const std::size_t second) {
    JointConfirmation joint;
    const std::size_t pair[2] = {first, second};
    for (std::size_t i : pair) {
      const CandidateConfirmation& alone = confirmation_of(i);
      joint.candidates.push_back(alone.candidate);
      joint.summary.members.push_back({alone.candidate.label(), alone.candidate.parameter, alone.value, alone.low, alone.high});
    }
    const Candidate& a = joint.candidates[0];
    const Candidate& b = joint.candidates[1];
    if (a.role == b.role && a.variant != b.variant)
      joint.summary.not_fitted = "both are variants of the " + a.role + " model, which takes one at a time";
    else if (n_calibration == experiments.size())
      joint.summary.not_fitted = "no experiment is held out to judge them together on";
    else if (refits >= diagnosis_max_refits)
      joint.summary.not_fitted = "no refit left (at most " + std::to_string(diagnosis_max_refits) + " in all)";
    if (!joint.summary.not_fitted.empty()) {
      say("  not fitted together: " + joint.summary.not_fitted);
      out.together = std::move(joint);
      return;
    }
    ++refits;
    say("fitting " + a.label() + " and " + b.label() + " together on the calibration set");
    FitSpec fs = extended_fit_spec();
    fs.start = with_candidate_variant(confirmation_of(first).fit.best, b);
    fs.start.set(b.parameter, confirmation_of(second).value);
    for (const Candidate& c : joint.candidates)
      if (!is_whole_number_parameter(c.parameter)) fs.fit.push_back(c.parameter);
    joint.over_alone.resize(2);
    try {
      joint.fit = run_fit(database, calibration, fs);
      account(joint.fit);
      for (JointSummary::Member& m : joint.summary.members) {
        const auto& row = joint.fit.json["parameters"][m.parameter];
        if (!row.is_object() || !row.value("fitted", false)) continue;  // a count: held at its own fit's value and interval
        m.value = row["value"].get<double>();
        if (row["ci95"].is_array()) m.low = row["ci95"][0].get<double>(), m.high = row["ci95"][1].get<double>();
      }
      double half_squared = 0.0, alone_half_squared[2] = {0.0, 0.0};
      for (std::size_t e = n_calibration; e < experiments.size(); ++e) {
        say("predicting " + experiments[e].id + " with both");
        SeedRuns after = simulate_seed_pairs(database, experiments[e], joint.fit.best, fit_seed_pairs(K), spec.run, spec.parallel_seeds);
        landed(after);
        const Experiment read_together = as_read_by(experiments[e], joint.fit.best);
        joint.held_out.push_back(compare_held_out(as_read_by(experiments[e], fit.parameters), read_together, objective_spec, base.runs[e].runs,
                                                  after.runs, out.calibration));
        const HeldOutComparison& h = joint.held_out.back();
        joint.summary.chi2_before += h.before.chi2, joint.summary.chi2_after += h.after.chi2;
        half_squared += half_width_squared_of(h);
        for (std::size_t k = 0; k < 2; ++k) {
          const ModelParameters& alone_best = confirmation_of(pair[k]).fit.best;
          SeedRuns alone = simulate_seed_pairs(database, experiments[e], alone_best, fit_seed_pairs(K), spec.run, spec.parallel_seeds);
          landed(alone);
          joint.over_alone[k].push_back(compare_held_out(as_read_by(experiments[e], alone_best), read_together, objective_spec, alone.runs,
                                                         after.runs, out.calibration));
          const HeldOutComparison& o = joint.over_alone[k].back();
          JointSummary::Member& m = joint.summary.members[k];
          m.chi2_alone += o.before.chi2, m.gain_over_alone += o.chi2_gain;
          alone_half_squared[k] += half_width_squared_of(o);
        }
      }
      const double gain = joint.summary.chi2_before - joint.summary.chi2_after;
      joint.summary.gain_low = gain - std::sqrt(half_squared), joint.summary.gain_high = gain + std::sqrt(half_squared);
      for (std::size_t k = 0; k < 2; ++k) {
        JointSummary::Member& m = joint.summary.members[k];
        m.gain_low = m.gain_over_alone - std::sqrt(alone_half_squared[k]), m.gain_high = m.gain_over_alone + std::sqrt(alone_half_squared[k]);
      }
      say(std::string("  together: held-out chi2 ") + number_text(joint.summary.chi2_before) + " -> " + number_text(joint.summary.chi2_after) +
          " (" + a.label() + " alone " + number_text(joint.summary.members[0].chi2_alone) + ", " + b.label() + " alone " +
          number_text(joint.summary.members[1].chi2_alone) + "): " + (joint.summary.better_than_each() ? "better than each alone" : "not better than each alone"));
    } catch (const std::runtime_error& failed) {
      joint.summary.failure = failed.what();
      say("  fitted together, not judged: " + joint.summary.failure);
    }
    out.together = std::move(joint);
  };
  std::optional<std::size_t> cause;
  std::vector<std::size_t> left;  // still alarmed once the cause is taken
  while (!queue.empty() && refits < diagnosis_max_refits && !cause) {
    const std::size_t index = queue.front();
    queue.erase(queue.begin());
    const std::optional<ModelParameters> extended = refit_and_judge(index);
    if (!extended) continue;
    cause = index;
    const auto [r, J] = once_taken({index}, *extended);
    left = still_alarmed(out.screening, r, J, queue);
    for (std::size_t i : left)
      say("  still alarmed once it is taken: " + out.screening.scores[i].candidate.label() + " (LM " +
          number_text(std::round(score_test(r, J, out.screening.scores[i].sensitivity).statistic * 100) / 100) + ")");
  }
  // A cause is taken; a rival is refitted side by side (from the base fit, not on top of the
  // cause), strongest first, while refits are left. Two extensions that soften the same curve both
  // predict better (a size-dependent weakening taken for the wall's friction, a wall friction for a
  // size exponent: results/diagnosis-power-study.md), so the held-out gain alone cannot choose.
  // What decides is whether each, once taken, leaves the other alarmed (accounts_for,
  // diagnosis_verdict.hpp): the one that accounts for the other, and not the reverse, is the cause;
  // when both or neither do, the verdict is ambiguous. The rivals: what is still alarmed once the
  // cause is taken; with spec.refit_rivals, also an alarmed candidate the cause accounts for, which
  // may account for the cause as well. No cheaper test of that was found: at its linearised fit
  // (the screening's directions, no run) a planted mu_wall took 28 % of alpha's score (55.8 to
  // 40.0), where its refit took all of it (0.86). Until 2026-12-24 what was left was only listed:
  // a planted beta of +2 was named mu_wall.
  std::set<std::size_t> challenged;
  if (cause) challenged.insert(*cause);
  for (const CauseSummary& s : summaries)  // refitted before the cause, predicting no better
    for (std::size_t i : alarmed)
      if (out.screening.scores[i].candidate.label() == s.label) challenged.insert(i);
  auto next_rival = [&]() -> std::optional<std::size_t> {
    for (std::size_t i : left)
      if (!challenged.count(i)) return i;
    if (spec.refit_rivals)
      for (std::size_t i : alarmed)
        if (!challenged.count(i)) return i;
    return std::nullopt;
  };
  while (cause && refits < diagnosis_max_refits) {
    const std::optional<std::size_t> next = next_rival();
    if (!next) break;
    const std::size_t rival = *next;
    challenged.insert(rival);
    queue.erase(std::remove(queue.begin(), queue.end(), rival), queue.end());
    const bool left_by_cause = std::find(left.begin(), left.end(), rival) != left.end();
    const std::string rival_label = out.screening.scores[rival].candidate.label();
    say((left_by_cause ? "still alarmed once " + out.screening.scores[*cause].candidate.label() + " is taken: "
                       : "alarmed, and accounted for by " + out.screening.scores[*cause].candidate.label() + ": ") +
        rival_label + "; refitting it side by side");
    const std::optional<ModelParameters> extended = refit_and_judge(rival);
    if (!extended) continue;
    const auto [r, J] = once_taken({rival}, *extended);
    CauseSummary& incumbent = summary_of(*cause);
    const bool leaves_cause = !accounts_for(out.screening, r, J, *cause);
    const ScoreTest cause_there = score_test(r, J, out.screening.scores[*cause].sensitivity);
    say("  once it is taken " + incumbent.label + (leaves_cause ? " still raises an alarm" : " no longer raises an alarm") + " (LM " +
        number_text(std::round(cause_there.statistic * 100) / 100) + ")");
    const RivalStanding standing = rival_standing(left_by_cause, leaves_cause);
    if (standing == RivalStanding::the_cause) {
      say("  it accounts for " + incumbent.label + ", and not the reverse: it is the cause instead");
      set_standing(*cause, rival_label, "", false);
      std::vector<std::size_t> among = queue;
      for (std::size_t i : left)
        if (i != rival && std::find(among.begin(), among.end(), i) == among.end()) among.push_back(i);
      cause = rival;
      left = still_alarmed(out.screening, r, J, among);
    } else if (standing == RivalStanding::accounted_for) {
      say("  " + incumbent.label + " accounts for it, and not the reverse: it stays the cause");
      set_standing(rival, incumbent.label, "", false);
    } else {
      const bool each = standing == RivalStanding::each_accounts;
      say(each ? "  each accounts for the other: one signature on these data, ambiguous" : "  neither accounts for the other: both act, or these data cannot tell them apart");
      set_standing(rival, "", incumbent.label, each);
      if (!each && !out.together) {
        refit_together(*cause, rival);
        if (out.together->summary.better_than_each()) {
          // Both taken: what is left is asked again at their joint fit, both directions projected out.
          const auto [r_both, J_both] = once_taken({*cause, rival}, out.together->fit.best);
          std::vector<std::size_t> among;
          for (std::size_t i : left)
            if (i != rival) among.push_back(i);
          left = still_alarmed(out.screening, r_both, J_both, among);
          for (std::size_t i : left) say("  still alarmed once both are taken: " + out.screening.scores[i].candidate.label());
        }
      }
    }
  }
  for (std::size_t i : left) out.still_alarmed.push_back(out.screening.scores[i].candidate.label());
  if (cause)
    for (std::size_t i : alarmed)
      if (!challenged.count(i) && std::find(left.begin(), left.end(), i) == left.end())
        out.accounted_for_by_the_cause.push_back(out.screening.scores[i].candidate.label());
  out.verdict = diagnosis_verdict(out.alarms, out.signatures, summaries, out.still_alarmed,
                                  out.together ? std::optional<JointSummary>(out.together->summary) : std::nullopt);
  return out;
}

}  // namespace ugm
