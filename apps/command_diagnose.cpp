// `ugmcalib diagnose`: the discrepancy analysis of a fit (calib/diagnosis.hpp): what the simulation
// gets wrong, which candidate extension explains it, and whether the extension predicts the held-out
// experiments better. Writes results/diagnosis_<name>.json and .md, the figures, and each extended
// fit as a fit file; records a `diagnosis` study in the run database. Renders only: every decision
// and threshold lives in calib/diagnosis_verdict.hpp.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include <gsl/gsl_cdf.h>

#include "apps/commands.hpp"
#include "apps/experiment_loading.hpp"
#include "apps/gnuplot_figure.hpp"
#include "apps/model_options.hpp"
#include "calib/diagnosis.hpp"
#include "calib/run_database.hpp"
#include "core/build_version.hpp"
#include "core/number_text.hpp"
#include "core/physics_version.hpp"
#include "io/atomic_file.hpp"
#include "io/packing_store.hpp"
#include "io/safe_file_stem.hpp"

namespace ugm::apps {

namespace {

struct DiagnoseOptions {
  std::string params;
  std::vector<std::string> experiments;
  std::string experiments_root = "experiments";
  std::string candidates = "all";
  DiagnosisSpec spec;
  bool no_propagate = false, quiet = false, json = false, plan_only = false;
  std::string db, out = "results", name;
};

std::string fixed(double x, int digits = 3) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*g", digits, x);
  return text;
}

void draw_signature(const MisfitSignature& s, const std::filesystem::path& dir, const std::string& stem) {
  GnuplotFigure f;
  f.name = stem + "_signature_" + s.experiment;
  if (!is_safe_file_stem(f.name)) return;
  f.csv = "observable,z,unit\n";
  for (const ObservableMisfit& o : s.observables)
    if (!o.says_nothing()) f.csv += o.name + "," + fixed(o.test.z(), 6) + "," + o.unit + "\n";
  f.script_body = "set title " + gnuplot_string(s.verdict()) + " noenhanced font 'Sans,8'\n"
                  "set ylabel 'z = (simulated - measured) / noise'\nset style fill solid 0.6\nset boxwidth 0.7\nset xtics rotate by -60 noenhanced\n"
                  "set yrange [*:*]\nset key off\n"
                  "plot " + gnuplot_string(f.name + ".csv") + " using 0:2:xtic(1) with boxes lc rgb '#4070b0', 2 with lines dt 2 lc rgb '#c03030', "
                  "-2 with lines dt 2 lc rgb '#c03030'\n";
  draw(f, dir);
}

void draw_screening(const Diagnosis& d, const std::filesystem::path& dir, const std::string& stem) {
  GnuplotFigure f;
  f.name = stem + "_screening";
  f.csv = "candidate,LM\n";
  for (const CandidateScore& c : d.screening.scores) f.csv += c.candidate.label() + "," + fixed(c.test.statistic, 6) + "\n";
  // The score the strongest candidate needs to raise an alarm: Holm's first step over the family.
  const double first_step = gsl_cdf_chisq_Qinv(diagnosis_false_alarm_rate / double(std::max<std::size_t>(1, d.alarms.members.size())), 1.0);
  f.script_body = "set title " + gnuplot_string("score statistics at the fit; dashed: the alarm threshold of the strongest (Holm over " +
                                                std::to_string(d.alarms.members.size()) + " tests)") + " noenhanced font 'Sans,9'\n"
                  "set ylabel 'LM (chi-square, 1 dof)'\nset style fill solid 0.6\nset boxwidth 0.7\nset xtics rotate by -30 noenhanced\nset key off\n"
                  "set yrange [0:*]\n"
                  "plot " + gnuplot_string(f.name + ".csv") + " using 0:2:xtic(1) with boxes lc rgb '#4070b0', " + fixed(first_step, 6) +
                  " with lines dt 2 lw 2 lc rgb '#c03030'\n";
  draw(f, dir);
}

void draw_held_out(const CandidateConfirmation& c, const std::filesystem::path& dir, const std::string& stem) {
  GnuplotFigure f;
  f.name = stem + "_held_out_" + c.candidate.parameter;
  if (!is_safe_file_stem(f.name)) return;
  f.csv = "experiment,before,after\n";
  for (const HeldOutComparison& h : c.held_out) f.csv += h.experiment + "," + fixed(h.before.chi2, 6) + "," + fixed(h.after.chi2, 6) + "\n";
  f.script_body = "set title " + gnuplot_string("held-out misfit (chi2) before and after " + c.candidate.label()) + " noenhanced font 'Sans,9'\n"
                  "set ylabel 'chi2 against the seed and repetition noise'\nset style data histograms\nset style histogram cluster gap 1\n"
                  "set style fill solid 0.6\nset yrange [0:*]\nset xtics noenhanced\n"
                  "plot " + gnuplot_string(f.name + ".csv") + " using 2:xtic(1) title 'base fit' lc rgb '#808080', '' using 3 title 'extended fit' lc rgb '#30a050'\n";
  draw(f, dir);
}

// Two candidates fitted together: each held-out experiment's chi2 at the base fit, at each alone and
// together (each bar from its own comparison with the joint fit, whose yardstick it shares).
void draw_held_out_together(const JointConfirmation& j, const std::filesystem::path& dir, const std::string& stem) {
  if (j.held_out.empty() || j.over_alone.size() != 2 || j.summary.members.size() != 2) return;
  GnuplotFigure f;
  f.name = stem + "_held_out_" + j.candidates[0].parameter + "_and_" + j.candidates[1].parameter;
  if (!is_safe_file_stem(f.name)) return;
  f.csv = "experiment,base,first_alone,second_alone,together\n";
  for (std::size_t e = 0; e < j.held_out.size(); ++e)
    f.csv += j.held_out[e].experiment + "," + fixed(j.held_out[e].before.chi2, 6) + "," + fixed(j.over_alone[0][e].before.chi2, 6) + "," +
             fixed(j.over_alone[1][e].before.chi2, 6) + "," + fixed(j.held_out[e].after.chi2, 6) + "\n";
  f.script_body = "set title " + gnuplot_string("held-out misfit (chi2): " + j.summary.members[0].label + " and " + j.summary.members[1].label) +
                  " noenhanced font 'Sans,8'\n"
                  "set ylabel 'chi2 against the seed and repetition noise'\nset style data histograms\nset style histogram cluster gap 1\n"
                  "set style fill solid 0.6\nset yrange [0:*]\nset xtics noenhanced\nset key noenhanced\n"
                  "plot " + gnuplot_string(f.name + ".csv") + " using 2:xtic(1) title 'base fit' lc rgb '#808080', '' using 3 title " +
                  gnuplot_string(j.candidates[0].parameter + " alone") + " lc rgb '#5080c0', '' using 4 title " +
                  gnuplot_string(j.candidates[1].parameter + " alone") + " lc rgb '#c08040', '' using 5 title 'together' lc rgb '#30a050'\n";
  draw(f, dir);
}

// A profiled candidate's chi2 over its grid, the 95 % threshold above the best and the interval.
void draw_profile(const CandidateConfirmation& c, const std::filesystem::path& dir, const std::string& stem) {
  GnuplotFigure f;
  f.name = stem + "_profile_" + c.candidate.parameter;
  if (!is_safe_file_stem(f.name) || !c.profile) return;
  double best_chi2 = NAN;
  f.csv = c.candidate.parameter + ",chi2\n";
  for (const ParameterProfile::Row& r : c.profile->rows) {
    if (!r.failed.empty()) continue;  // not evaluated: no point to draw
    f.csv += fixed(r.value, 6) + "," + fixed(r.chi2, 6) + "\n";
    if (r.value == c.profile->best) best_chi2 = r.chi2;
  }
  if (!std::isfinite(best_chi2)) return;
  const std::string threshold = fixed(best_chi2 + profile_chi2_95, 6);
  f.script_body = "set title " + gnuplot_string("profile of " + c.candidate.label() + " on the calibration set: 95 % [" + fixed(c.profile->low, 3) +
                                                ", " + fixed(c.profile->high, 3) + "]") + " noenhanced font 'Sans,9'\n"
                  "set xlabel " + gnuplot_string(c.candidate.parameter) + " noenhanced\nset ylabel 'chi2, the base parameters stepped at each value'\n"
                  "set key top left\nset yrange [0:*]\n"
                  "set arrow from " + fixed(c.profile->low, 6) + ", graph 0 to " + fixed(c.profile->low, 6) + ", graph 1 nohead dt 3 lc rgb '#30a050'\n"
                  "set arrow from " + fixed(c.profile->high, 6) + ", graph 0 to " + fixed(c.profile->high, 6) + ", graph 1 nohead dt 3 lc rgb '#30a050'\n"
                  "plot " + gnuplot_string(f.name + ".csv") + " using 1:2 with linespoints pt 7 lc rgb '#4070b0' title 'chi2', " + threshold +
                  " with lines dt 2 lc rgb '#c03030' title 'best + 3.84'\n";
  draw(f, dir);
}

std::string markdown(const Diagnosis& d, const nlohmann::ordered_json& head, const DiagnosisPlan& plan) {
  std::ostringstream md;
  md << "# Diagnosis of " << head["params"].get<std::string>() << "\n\n";
  md << "**Verdict** (" << d.verdict.kind << "): " << d.verdict.text << "\n\n";
  md << "Made by `" << head["command"].get<std::string>() << "` (code " << head["code_version"].get<std::string>() << ", "
     << head["physics_version"].get<std::string>() << "), K = " << head["seeds"].get<int>() << " seed pairs (k, k) per experiment. "
     << "Calibration set: " << nlohmann::json(d.calibration).dump() << "; held out: " << nlohmann::json(d.held_out).dump() << ". "
     << d.runs_simulated << " DEM runs simulated, " << d.runs_reused << " reused (plan: " << plan.text() << "); "
     << fixed(head["wall_s"].get<double>(), 4) << " s.\n\n";
  md << "## How to read it\n\n"
     << "Every test asks whether the simulation misses the measurements by more than the noise: the seed scatter of the mean of K "
        "simulated specimens, the scatter of the mean of the n measured repetitions and, in the signatures, the fit's parameter "
        "uncertainty carried by the screening's central differences in the fitted parameters (J C J^T). All the tests of this diagnosis form one family (the signature groups of every experiment "
        "and each candidate's score); Holm's step-down keeps the chance of any alarm on data the model could have made at "
     << diagnosis_false_alarm_rate << ". A candidate is named when its score raises an alarm, is refitted with the base parameters on "
        "the calibration set and is a cause only if it then predicts the held-out experiments (or, with several calibration experiments and none held out, each of them "
        "left out of both models' refits) better than the base fit by more than the seed noise (the 95 % jackknife interval of the chi2 gain above zero). A candidate still alarmed once "
        "the cause is taken is refitted side by side: it is the cause instead if, once it is taken, the first no longer raises an alarm; "
        "if each leaves the other alarmed, the two are fitted together, and both are causes when together they predict better than each alone (else the verdict is ambiguous and names both). calib/README.md gives the design and its references.\n\n";
  md << "## Signatures at the fit\n\n| experiment | group | statistic | dof | p | p (Holm, family) |\n|---|---|---|---|---|---|\n";
  std::size_t member = 0;
  for (const MisfitSignature& s : d.signatures)
    for (const GroupTest& g : s.groups) {
      md << "| " << s.experiment << " | " << g.name << " | " << fixed(g.statistic) << " | " << g.dof << " | " << fixed(g.p_value, 2) << " | "
         << fixed(d.alarms.members[member].p_holm, 2) << (d.alarms.members[member].alarm() ? " **alarm**" : "") << " |\n";
      ++member;
    }
  md << "\nPer observable (z beyond +-2 in bold; sieve classes nothing moved in or out of left out):\n\n"
        "| experiment | observable | simulated | measured | noise sd | z |\n|---|---|---|---|---|---|\n";
  for (const MisfitSignature& s : d.signatures)
    for (const ObservableMisfit& o : s.observables) {
      if (o.says_nothing()) continue;
      const double sd = std::sqrt(std::pow(o.test.seed_sd_of_mean, 2) + std::pow(o.test.measured_sd_of_mean, 2) + std::pow(o.test.parameter_sd, 2));
      const bool big = std::abs(o.test.z()) > 2.0;
      md << "| " << s.experiment << " | " << o.name << " (" << o.unit << ") | " << fixed(o.test.simulated, 4) << " | " << fixed(o.test.measured, 4)
         << " | " << fixed(sd) << " | " << (big ? "**" : "") << fixed(o.test.z()) << (big ? "**" : "") << " |\n";
    }
  md << "\n## Screening\n\n" << d.screening.base_points << " points for the base directions, " << d.screening.candidate_points
     << " for the candidates.\n\n| candidate | LM | p | p (Holm, family) | absorbed by a base refit | one-step change +- se |\n|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < d.screening.scores.size(); ++i) {
    const CandidateScore& c = d.screening.scores[i];
    const auto& m = d.alarms.members[d.alarms.first_candidate + i];
    if (!c.not_screened.empty()) {
      md << "| " << c.candidate.label() << " | not screened: " << c.not_screened << " | | | | |\n";
      continue;
    }
    md << "| " << c.candidate.label() << " | " << fixed(c.test.statistic) << " | " << fixed(c.test.p_value, 2) << " | " << fixed(m.p_holm, 2)
       << (m.alarm() ? " **alarm**" : "") << " | ";
    // A candidate that moves no residual is not absorbed: these data do not see it at all.
    if (c.sensitivity.size() == 0 || c.sensitivity.norm() == 0.0)
      md << "not seen: no residual moves | |\n";
    else
      md << fixed(100.0 * c.test.absorbed_share, 3) << " % | " << fixed(c.test.step) << " +- " << fixed(c.test.step_stderr) << " |\n";
  }
  std::vector<std::string> left_out;
  for (const std::string& l : d.screening.base_seeds_left_out) left_out.push_back("the base direction of " + l);
  for (const CandidateScore& c : d.screening.scores)
    for (const std::string& l : c.seeds_left_out) left_out.push_back(c.candidate.label() + ": " + l);
  if (!left_out.empty()) {
    md << "\nDerivatives taken from the seed pairs that ran at both of their points, a run of these having failed:\n\n";
    for (const std::string& l : left_out) md << "- " << l << "\n";
  }
  md << "\n## Refitted candidates and their confirmation\n\n";
  if (d.confirmations.empty() && d.not_seen_by_calibration.empty() && d.not_judged.empty()) md << "None refitted: no candidate's score raises an alarm.\n";
  if (!d.not_seen_by_calibration.empty())
    md << "Alarmed but not refitted, since the calibration set cannot estimate them (it does not move with them beyond what the "
          "base parameters absorb; their value would come from the held-out data it is judged on): "
       << nlohmann::json(d.not_seen_by_calibration).dump() << ".\n\n";
  if (!d.not_judged.empty()) {
    md << "Refitted but not judged, a run of the extended fit or of its predictions having failed (recorded so in the run database); "
          "none of these can be a cause:\n\n";
    for (const std::string& n : d.not_judged) md << "- " << n << "\n";
    md << "\n";
  }
  if (!d.still_alarmed.empty())
    md << "Still raising an alarm once the cause is taken (at the extended fit, the cause's direction projected out; those below were "
          "refitted side by side, while refits were left): "
       << nlohmann::json(d.still_alarmed).dump() << ".\n\n";
  if (!d.accounted_for_by_the_cause.empty())
    md << "Alarmed beside the cause, and no longer once it is taken (not refitted side by side: whether they account for the cause "
          "as well, which would make the verdict ambiguous, is asked with --refit-rivals): "
       << nlohmann::json(d.accounted_for_by_the_cause).dump() << ".\n\n";
  for (const CandidateConfirmation& c : d.confirmations) {
    md << "### " << c.candidate.label() << "\n\n" << c.candidate.parameter << " = " << fixed(c.value, 4) << ", 95 % [" << fixed(c.low, 4) << ", "
       << fixed(c.high, 4) << "] (" << c.interval_method << "); extended fit objective " << fixed(c.fit.json.value("objective", 0.0))
       << " over " << c.fit.json.value("dem_runs", 0) << " runs.\n\n";
    if (c.profile) {
      md << "Its profile on the calibration set (chi2 after two Gauss-Newton steps of the base parameters at each value; within "
         << fixed(profile_chi2_95) << " of the best: the interval):\n\n| " << c.candidate.parameter << " | chi2 |\n|---|---|\n";
      for (const ParameterProfile::Row& r : c.profile->rows)
        md << "| " << number_text(r.value) << " | " << (r.failed.empty() ? fixed(r.chi2) : "not evaluated: " + r.failed) << (r.value == c.profile->best ? " (best)" : "")
           << " |\n";
      md << "\n";
    }
    if (c.held_out.empty()) {
      md << "No experiment was held out from the fit, so the extension cannot be judged on data it did not see.\n\n";
      continue;
    }
    md << "| held out | chi2 before | after | dof | curve rms % before | after | Bg error before | after | sieves rms before | after | gain 95 % |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const HeldOutComparison& h : c.held_out)
      md << "| " << h.experiment << (h.fitted_on == d.calibration ? "" : " (left out: both refitted on " + nlohmann::json(h.fitted_on).dump() + ")")
         << " | " << fixed(h.before.chi2) << " | " << fixed(h.after.chi2) << " | " << h.before.dof << " | "
         << fixed(h.before.curve_rms_percent) << " | " << fixed(h.after.curve_rms_percent) << " | " << fixed(h.before.bg_error_points) << " | "
         << fixed(h.after.bg_error_points) << " | " << fixed(h.before.sieves_rms_points) << " | " << fixed(h.after.sieves_rms_points) << " | ["
         << fixed(h.gain_low) << ", " << fixed(h.gain_high) << "] |\n";
    md << "\nIn all: chi2 gain " << fixed(c.chi2_gain) << ", 95 % [" << fixed(c.gain_low) << ", " << fixed(c.gain_high) << "]: "
       << (!c.predicts_better()           ? "predicts no better, not a cause"
           : !c.accounted_for_by.empty() ? "predicts better, but " + c.accounted_for_by +
                                               ", refitted side by side, accounts for it (once that is taken this no longer raises an alarm, "
                                               "while that still did once this was taken): not the cause"
           : !c.beside.empty()           ? "predicts better beside " + c.beside + ", " + (c.each_accounts ? "each" : "neither") +
                                               " accounting for the other's alarm: the verdict is ambiguous"
                                         : std::string("predicts better, a cause"))
       << ".\n\n";
  }
  if (d.together) {
    const JointConfirmation& j = *d.together;
    const JointSummary& s = j.summary;
    md << "### Fitted together: " << s.members[0].label << " and " << s.members[1].label << "\n\n"
       << "Each predicted better alone and each left the other alarmed once it was taken: both may act.\n\n";
    if (!s.not_fitted.empty()) md << "Not fitted together: " << s.not_fitted << ".\n\n";
    else if (!s.failure.empty()) md << "Fitted together, not judged: " << s.failure << ".\n\n";
    else {
      for (const JointSummary::Member& m : s.members)
        md << "- " << m.parameter << " = " << fixed(m.value, 4) << ", 95 % [" << fixed(m.low, 4) << ", " << fixed(m.high, 4) << "]\n";
      md << "\nExtended fit objective " << fixed(j.fit.json.value("objective", 0.0)) << " over " << j.fit.json.value("dem_runs", 0)
         << " runs (the linearised intervals of the joint fit; a count is held at its own fit's value).\n\n"
         << "| held out | against | chi2 of it | chi2 together | gain 95 % |\n|---|---|---|---|---|\n";
      for (const HeldOutComparison& h : j.held_out)
        md << "| " << h.experiment << " | the base fit | " << fixed(h.before.chi2) << " | " << fixed(h.after.chi2) << " | [" << fixed(h.gain_low)
           << ", " << fixed(h.gain_high) << "] |\n";
      for (std::size_t k = 0; k < j.over_alone.size() && k < s.members.size(); ++k)
        for (const HeldOutComparison& h : j.over_alone[k])
          md << "| " << h.experiment << " | " << s.members[k].label << " alone | " << fixed(h.before.chi2) << " | " << fixed(h.after.chi2) << " | ["
             << fixed(h.gain_low) << ", " << fixed(h.gain_high) << "] |\n";
      md << "\nTogether they " << (s.better_than_each() ? "predict better than the base fit and than each alone: both are causes"
                                                          : "do not predict better than each alone: the verdict stays ambiguous")
         << ".\n\n";
    }
  }
  md << "\n## Decisions this report rests on\n\n"
     << "- The screening and the extended fits use the fit's objective with the sieves added wherever a repetition has both sieve "
        "analyses (a fragment rule shows nowhere else); the held-out misfit is the signature's chi2 summed over its groups, without "
        "parameter uncertainty on either side.\n"
     << "- An instrument candidate is searched with the base parameters, the record read again at each point (no run of its own); a "
        "whole-number candidate (max_fractures) is estimated by its profile over the counts, and the wall's friction (mu_wall, which "
        "trades with E along a curved valley) by its profile over 7 values of its search range and the base value, the extended fit "
        "searched from the best (at each value the base parameters stepped on the calibration set; the interval: where chi2 is within "
        "the 95 % likelihood-ratio threshold of the best, a continuous one's ends interpolated linearly).\n"
     << "- With several calibration experiments and none held out, each is left out in turn: the base and the extended model are "
        "both refitted on the others (each from one Gauss-Newton step on their rows) and predict it. Where experiments are held out, "
        "they alone judge: a parameter that only the calibration experiments together identify cannot be predicted from one of them.\n"
     << "- The alarmed candidates are refitted strongest first until one predicts the held-out data better (at most "
     << diagnosis_max_refits << " refits in all); what still raises an alarm once it is taken is refitted side by side from the base fit, "
        "and takes its place as the cause when, once it is taken, the first no longer raises an alarm (it accounts for the first's "
        "misfit, and not the reverse); if each accounts for the other (asked only with --refit-rivals, which refits the "
        "alarmed candidates the cause accounts for too), the verdict is ambiguous; if each leaves the other alarmed, the two are "
        "fitted together (a refit more) and are both causes when together they predict the held-out data better than each alone, "
        "the verdict ambiguous otherwise.\n"
     << "- A dataset's provenance is never read.\n";
  return md.str();
}

void run(const DiagnoseOptions& o, const std::string& command_line, RunFarm* farm) {
  const auto start = std::chrono::steady_clock::now();
  const FitRecord fit = fit_record_from_file(o.params);
  DiagnosisSpec spec = o.spec;
  spec.propagate = !o.no_propagate;
  if (o.candidates != "all") {
    std::stringstream list(o.candidates);
    for (std::string name; std::getline(list, name, ',');)
      if (!name.empty()) spec.candidates.push_back(name);
    if (spec.candidates.empty()) throw std::invalid_argument("--candidates '" + o.candidates + "': expected all or a comma-separated list");
  }
  if (!fit.preparation.is_null() && fit.preparation != nlohmann::json::parse(preparation_json(spec.run.preparation).dump()))
    std::cerr << "warning: " << o.params << " was fitted on specimens prepared as " << fit.preparation.dump() << "; diagnosing with "
              << preparation_json(spec.run.preparation).dump() << " (give the fit's preparation options)\n";
  take_fits_speed_control(fit.target_inertial_number, spec.run, o.params);
  std::vector<Experiment> experiments;
  for (const std::string& id : o.experiments) {
    experiments.push_back(load_experiment_and_warn(id, o.experiments_root));
    if (!experiments.back().has_measurements())
      throw std::invalid_argument(experiments.back().id + ": no repetitions, so nothing to diagnose against (" +
                                  experiments.back().definition_file.string() + ")");
  }
  std::string calibration_name;
  for (const std::string& id : fit.experiments) calibration_name += (calibration_name.empty() ? "" : "_and_") + id;
  const std::string name = o.name.empty() ? calibration_name : o.name;
  if (!is_safe_file_stem("diagnosis_" + name)) throw std::invalid_argument("--name '" + name + "': expected " + safe_file_stem_rule);
  const std::string stem = "diagnosis_" + name;
  const std::filesystem::path dir = o.out;
  require_writable_folder(dir);
  check_run_options(spec.run);
  const std::filesystem::path db_path = default_run_database_path(o.db);
  const DiagnosisPlan plan = plan_diagnosis(db_path, fit, experiments, spec);
  if (!o.quiet || o.plan_only) std::cerr << "diagnosis plan: " << plan.text() << "\n";
  if (o.plan_only) return;

  RunDatabase db(db_path);
  const nlohmann::ordered_json arguments = {{"params", o.params}, {"experiments", o.experiments}, {"candidates", o.candidates},
                                            {"seeds", spec.seeds}, {"propagate", spec.propagate}, {"refit_max_evals", spec.refit_max_evals}, {"refit_rivals", spec.refit_rivals}};
  const std::int64_t study = db.begin_study("diagnosis", calibration_name, arguments);
  Diagnosis d;
  try {
    d = diagnose({db_path, farm}, fit, experiments, spec, [&](const std::string& line) {
      if (!o.quiet) std::cerr << line << "\n";
    });
    for (std::int64_t id : d.run_ids) db.link_study_run(study, id, "diagnosis");
  } catch (const std::exception& error) {
    db.finish_study(study, "failed", {{"error", error.what()}});
    throw;
  }
  nlohmann::ordered_json head = {{"params", o.params}, {"command", command_line}, {"seeds", spec.seeds > 0 ? spec.seeds : fit.seeds}};
  head["code_version"] = build_version();
  head["physics_version"] = physics_version;
  head["study_id"] = study;
  head["database"] = db_path.string();
  head["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::ordered_json out = head;
  const nlohmann::ordered_json body = d.to_json();
  for (const auto& [key, value] : body.items()) out[key] = value;
  out["plan"] = {{"points", plan.points}, {"runs", plan.runs}, {"recorded", plan.recorded}, {"estimated_s", plan.estimated_s}};
  nlohmann::ordered_json fits = nlohmann::ordered_json::array();
  try {
    for (const CandidateConfirmation& c : d.confirmations) {
      const std::string fit_stem = stem + "_fit_" + c.candidate.parameter;
      write_file_atomically(dir / (fit_stem + ".json"), c.fit.json.dump(2) + "\n");
      fits.push_back((dir / (fit_stem + ".json")).string());
    }
    if (d.together && d.together->summary.not_fitted.empty() && d.together->summary.failure.empty()) {
      const std::string fit_stem = stem + "_fit_" + d.together->candidates[0].parameter + "_and_" + d.together->candidates[1].parameter;
      write_file_atomically(dir / (fit_stem + ".json"), d.together->fit.json.dump(2) + "\n");
      fits.push_back((dir / (fit_stem + ".json")).string());
    }
    out["extended_fit_files"] = fits;
    write_file_atomically(dir / (stem + ".json"), out.dump(2) + "\n");
    write_file_atomically(dir / (stem + ".md"), markdown(d, head, plan));
    for (const MisfitSignature& s : d.signatures) draw_signature(s, dir, stem);
    draw_screening(d, dir, stem);
    for (const CandidateConfirmation& c : d.confirmations) {
      if (!c.held_out.empty()) draw_held_out(c, dir, stem);
      draw_profile(c, dir, stem);
    }
    if (d.together) draw_held_out_together(*d.together, dir, stem);
  } catch (const std::exception& error) {
    db.finish_study(study, "failed", {{"error", std::string("results not written: ") + error.what()}});
    throw;
  }
  db.finish_study(study, "done", {{"verdict", d.verdict.to_json()}, {"report", (dir / (stem + ".md")).string()}});
  if (o.json) {
    std::cout << out.dump() << "\n";
    return;
  }
  std::printf("verdict (%s): %s\n", d.verdict.kind.c_str(), d.verdict.text.c_str());
  for (const MisfitSignature& s : d.signatures) std::printf("  %s\n", s.verdict().c_str());
  std::printf("%d DEM runs simulated, %d reused; wrote %s\n", d.runs_simulated, d.runs_reused, (dir / (stem + ".md")).string().c_str());
}

}  // namespace

void add_diagnose_command(CLI::App& app, RunFarm* farm) {
  auto o = std::make_shared<DiagnoseOptions>();
  auto line = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("diagnose", "Find what a fit gets wrong, name the candidate extension that explains it, and test it on held-out experiments");
  cmd->add_option("--params", o->params, "the base fit (fit_*.json); its experiments are the calibration set")->required();
  cmd->add_option("--experiment", o->experiments, "experiment id or folder (repeatable): the fit's own and any held out")->required();
  cmd->add_option("--experiments-root", o->experiments_root, "where experiment ids are looked up")->capture_default_str();
  cmd->add_option("--candidates", o->candidates, "all, or a comma-separated list of candidate parameters or variants (alpha, beta, ...)")
      ->capture_default_str();
  cmd->add_option("--seeds", o->spec.seeds, "K seed pairs per experiment (default: the fit's)");
  cmd->add_option("--refit-max-evals", o->spec.refit_max_evals, "evaluations per extended fit")->capture_default_str();
  cmd->add_flag("--refit-rivals", o->spec.refit_rivals,
                "also refit side by side the alarmed candidates the cause accounts for, asking whether they account for it too "
                "(an ambiguous verdict if so; a fit each, within the 3 refits)");
  cmd->add_flag("--no-propagate", o->no_propagate, "leave the fit's parameter uncertainty out of the signatures");
  cmd->add_flag("--plan", o->plan_only, "print the runs and the time it would take, and stop");
  add_threads_option(*cmd, o->spec.parallel_seeds, "seeds simulated at once (default: one per core); under mpirun, threads per worker rank");
  cmd->add_option("--cache", o->spec.run.cache_dir, "packing cache folder")->capture_default_str();
  add_preparation_options(*cmd, o->spec.run.preparation);
  add_target_inertial_number_option(*cmd, o->spec.run.target_inertial_number);
  cmd->add_option("--db", o->db, "run database (default: $UGMCALIB_DB, else ugmcalib-runs.sqlite here)");
  cmd->add_option("--out", o->out, "folder of the report, the figures and the extended fits")->capture_default_str();
  cmd->add_option("--name", o->name, "report stem: diagnosis_<name>.md (default: the calibration set's name)");
  cmd->add_flag("--json", o->json, "print the diagnosis file on stdout");
  cmd->add_flag("--quiet", o->quiet, "no progress on stderr");
  cmd->callback([o, farm] {
    std::string command_line = "ugmcalib diagnose --params " + o->params;
    for (const std::string& e : o->experiments) command_line += " --experiment " + e;
    if (o->candidates != "all") command_line += " --candidates " + o->candidates;
    if (o->spec.seeds > 0) command_line += " --seeds " + std::to_string(o->spec.seeds);
    run(*o, command_line, farm);
  });
}

}  // namespace ugm::apps
