// `ugmcalib laws`: the contact, failure and stiffness-bound numbers of one contact, and a figure of
// the normal law with its unloading branches.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/commands.hpp"
#include "apps/model_options.hpp"
#include "apps/gnuplot_figure.hpp"
#include "core/contact_pair.hpp"
#include "core/normal_law.hpp"
#include "core/stiffness_bound.hpp"
#include "core/tangential_law.hpp"
#include "core/units.hpp"
#include "core/weibull_failure.hpp"

namespace ugm::apps {

namespace {

struct LawsOptions {
  ModelParameters parameters;  // E, nu, mu, sigma_w and m of the parameter table
  double diameter_mm = 13.0;
  double partner_diameter_mm = 13.0;
  bool wall = false;
  double force_bound_kN = 35.0;
  std::string out;
  bool json = false;
};

std::string normal_law_csv(const NormalLaw& law) {
  // Loading to 4 hL, and unloading branches from one overlap in each regime.
  const double end = 4.0 * law.plastic_overlap_m();
  const double unload_from[] = {0.5 * (law.asperity_overlap_m() + law.plastic_overlap_m()),
                                2.0 * law.plastic_overlap_m(), end};
  std::ostringstream csv;
  csv << "overlap_mm,loading_force_N,unload_hertz_N,unload_plastic_N,unload_deep_N\n";
  constexpr int samples = 400;
  for (int i = 0; i <= samples; ++i) {
    const double h = end * i / samples;
    csv << units::m_to_mm(h) << ',' << law.loading_force(h);
    for (double h_max : unload_from) {
      csv << ',';
      if (h <= h_max) csv << law.evaluate(h, NormalHistory{h_max}).force_N;
    }
    csv << '\n';
  }
  return csv.str();
}

std::string format_mm(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", units::m_to_mm(metres));
  return text;
}

void run(const LawsOptions& o) {
  o.parameters.validate();
  const ModelParameters& p = o.parameters;
  const ElasticSolid particle{units::GPa_to_Pa(p.value("E_GPa")), p.value("nu")};
  const double radius = units::mm_to_m(o.diameter_mm) / 2.0;
  const double r0 = o.wall ? effective_radius_against_wall(radius)
                           : effective_radius(radius, units::mm_to_m(o.partner_diameter_mm) / 2.0);
  const double e_eff = o.wall ? effective_modulus_against_wall(particle) : effective_modulus(particle, particle);
  const NormalLaw law(r0, e_eff);
  const TangentialLaw tangential(p.value("nu"), p.value("mu"));
  const ContactStiffnessBound bound = max_contact_stiffness(law, tangential, units::kN_to_N(o.force_bound_kN));
  const WeibullFailure failure({units::MPa_to_Pa(p.value("sigma_w_MPa")), p.value("m")});

  const nlohmann::ordered_json out = {
      {"contact", o.wall ? "particle-wall" : "particle-particle"},
      {"effective_radius_mm", units::m_to_mm(r0)},
      {"effective_modulus_GPa", units::Pa_to_GPa(e_eff)},
      {"kp_N_per_m1.5", law.kp()},
      {"hs_mm", units::m_to_mm(law.asperity_overlap_m())},
      {"Fs_N", law.asperity_force_N()},
      {"h1_mm", units::m_to_mm(law.hertz_offset_m())},
      {"hL_mm", units::m_to_mm(law.plastic_overlap_m())},
      {"F_at_hL_N", law.plastic_onset_force_N()},
      {"plastic_slope_N_per_mm", law.plastic_slope_N_per_m() * units::metre_per_mm},
      {"force_bound_kN", o.force_bound_kN},
      {"max_normal_stiffness_N_per_mm", bound.normal_N_per_m * units::metre_per_mm},
      {"max_tangential_stiffness_N_per_mm", bound.tangential_N_per_m * units::metre_per_mm},
      {"median_critical_force_N", failure.critical_force_N(0.5, r0)},
      {"median_failure_stress_MPa", units::Pa_to_MPa(failure.failure_stress_Pa(0.5, r0))}};
  if (o.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    for (const auto& [key, value] : out.items()) std::cout << key << " = " << value << "\n";
  }
  if (!o.out.empty()) {
    const GnuplotFigure figure{
        "normal_law", normal_law_csv(law),
        "set title 'Normal contact law (MODEL.md §3), R0 = " + format_mm(r0) + " mm'\n"
        "set xlabel 'overlap h (mm)'\nset ylabel 'normal force F_N (N)'\nset key left top\n"
        "plot for [c=2:5] 'normal_law.csv' using 1:c with lines lw 2\n"};
    std::cerr << "wrote " << draw(figure, o.out).string() << "\n";
  }
}

}  // namespace

void add_laws_command(CLI::App& app) {
  auto options = std::make_shared<LawsOptions>();
  CLI::App* cmd = app.add_subcommand("laws", "Numbers of the contact and failure laws at one contact; --out draws the normal law");
  for (const char* name : {"E_GPa", "nu", "mu"}) add_model_parameter_option(*cmd, options->parameters, name);
  cmd->add_option("--diameter-mm", options->diameter_mm, "particle diameter (mm)")->capture_default_str();
  cmd->add_option("--partner-diameter-mm", options->partner_diameter_mm, "diameter of the other particle (mm)")->capture_default_str();
  cmd->add_flag("--wall", options->wall, "contact with a rigid wall instead of a particle");
  for (const char* name : {"sigma_w_MPa", "m"}) add_model_parameter_option(*cmd, options->parameters, name);
  cmd->add_option("--force-bound-kN", options->force_bound_kN, "largest contact force for the stiffness bound (kN)")->capture_default_str();
  cmd->add_option("--out", options->out, "folder for normal_law.{csv,gp,png}");
  cmd->add_flag("--json", options->json, "print one JSON object");
  cmd->callback([options] { run(*options); });
}

}  // namespace ugm::apps
