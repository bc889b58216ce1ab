// `ugmcalib gradation`: the specimen a gradation and a mass make — particle count and how well the
// drawn diameters reproduce the gradation on each sieve.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "apps/commands.hpp"
#include "core/number_distribution.hpp"
#include "core/sieve_analysis.hpp"
#include "core/number_text.hpp"
#include "core/units.hpp"
#include "core/volume_gradation.hpp"

namespace ugm::apps {

namespace {

struct GradationOptions {
  std::vector<double> fuller_mm;
  double fuller_exponent = 0.5;
  std::vector<double> sieves_mm;
  std::vector<double> passing_percent;
  double mass_g = 0.0;
  double density_kg_m3 = 2650.0;
  std::uint64_t seed = 1;
  std::string sampling = "stratified";
  bool json = false;
};

VolumeGradation gradation_from(const GradationOptions& o) {
  if (!o.fuller_mm.empty() && !o.sieves_mm.empty())
    throw std::invalid_argument("give either --fuller-mm or --sieves-mm/--passing-percent, not both");
  if (!o.fuller_mm.empty()) {
    if (o.fuller_mm.size() != 2)
      throw std::invalid_argument("--fuller-mm: expected two sizes MIN,MAX in mm, got " +
                                  std::to_string(o.fuller_mm.size()) + " values");
    return VolumeGradation::fuller(units::mm_to_m(o.fuller_mm[0]), units::mm_to_m(o.fuller_mm[1]),
                                   o.fuller_exponent);
  }
  if (o.sieves_mm.empty()) throw std::invalid_argument("give a gradation: --fuller-mm MIN,MAX or --sieves-mm with --passing-percent");
  std::vector<double> sieves_m, passing;
  for (double s : o.sieves_mm) sieves_m.push_back(units::mm_to_m(s));
  for (double p : o.passing_percent) passing.push_back(p / 100.0);
  return VolumeGradation::sieve_table(sieves_m, passing);
}

void run(const GradationOptions& o) {
  const VolumeGradation gradation = gradation_from(o);
  if (!(o.mass_g > 0.0 && std::isfinite(o.mass_g))) throw std::invalid_argument("--mass-g: expected a positive mass in g, got " + number_text(o.mass_g));
  if (!(o.density_kg_m3 > 0.0)) throw std::invalid_argument("--density-kg-m3: expected a positive density, got " + std::to_string(o.density_kg_m3));
  const SizeSampling sampling = o.sampling == "independent" ? SizeSampling::independent : SizeSampling::stratified;

  const NumberDistribution distribution(gradation);
  const double solid_volume_m3 = units::g_to_kg(o.mass_g) / o.density_kg_m3;
  const std::size_t count = particle_count_for_solid_volume(distribution, solid_volume_m3);
  if (count > max_dem_particles)
    throw std::invalid_argument("--mass-g " + number_text(o.mass_g) + ": about " + number_text(static_cast<double>(count), 3) + " particles; at most " +
                                std::to_string(max_dem_particles) + " can be drawn (a smaller mass, or coarser sizes)");
  SeededRandom random(o.seed);
  const std::vector<double> diameters = sample_diameters(distribution, count, random, sampling);
  const double drawn_volume_m3 = std::accumulate(diameters.begin(), diameters.end(), 0.0,
                                                 [](double sum, double d) { return sum + M_PI / 6.0 * d * d * d; });

  const SieveSet sieves = SieveSet::paper_default();
  const std::vector<double> retained = sieve_spheres(sieves, diameters).retained_percent();
  nlohmann::json rows = nlohmann::json::array();
  double passing_drawn = 0.0;
  for (std::size_t k = 0; k < sieves.openings_m().size(); ++k) {
    passing_drawn += retained[k];  // class k is finer than sieve k
    const double opening = sieves.openings_m()[k];
    if (opening < gradation.min_diameter_m() || opening > gradation.max_diameter_m()) continue;
    rows.push_back({{"sieve_mm", units::m_to_mm(opening)},
                    {"target_passing_percent", 100.0 * gradation.passing_fraction(opening)},
                    {"drawn_passing_percent", passing_drawn}});
  }
  nlohmann::json out = {
      {"min_diameter_mm", units::m_to_mm(gradation.min_diameter_m())},
      {"max_diameter_mm", units::m_to_mm(gradation.max_diameter_m())},
      {"mass_g", o.mass_g},
      {"density_kg_m3", o.density_kg_m3},
      {"mean_particle_volume_mm3", distribution.mean_particle_volume_m3() * 1e9},
      {"n_particles", count},
      {"seed", o.seed},
      {"sampling", o.sampling},
      {"drawn_mass_g", units::kg_to_g(drawn_volume_m3 * o.density_kg_m3)},
      {"sieves", rows}};
  if (o.json) {
    std::cout << out.dump(2) << "\n";
    return;
  }
  std::printf("gradation %.3g-%.3g mm, specimen %.1f g at %.0f kg/m3\n", out["min_diameter_mm"].get<double>(),
              out["max_diameter_mm"].get<double>(), o.mass_g, o.density_kg_m3);
  std::printf("mean particle volume %.3f mm3 -> %zu particles\n", out["mean_particle_volume_mm3"].get<double>(), count);
  std::printf("drawn (seed %llu, %s sampling): %.1f g of solid\n", static_cast<unsigned long long>(o.seed),
              o.sampling.c_str(), out["drawn_mass_g"].get<double>());
  std::printf("%10s %18s %17s %12s\n", "sieve_mm", "target_passing_%", "drawn_passing_%", "diff_pp");
  for (const auto& row : rows) {
    const double target = row["target_passing_percent"], drawn = row["drawn_passing_percent"];
    std::printf("%10.3f %18.3f %17.3f %12.3f\n", row["sieve_mm"].get<double>(), target, drawn, drawn - target);
  }
}

}  // namespace

void add_gradation_command(CLI::App& app) {
  auto options = std::make_shared<GradationOptions>();
  CLI::App* cmd = app.add_subcommand(
      "gradation", "Particle count of a specimen and how well drawn diameters reproduce its gradation");
  cmd->add_option("--fuller-mm", options->fuller_mm, "Fuller / maximum density line over MIN,MAX (mm)")
      ->delimiter(',');
  cmd->add_option("--fuller-exponent", options->fuller_exponent, "Fuller exponent n")->capture_default_str();
  cmd->add_option("--sieves-mm", options->sieves_mm, "sieve table openings (mm), increasing")->delimiter(',');
  cmd->add_option("--passing-percent", options->passing_percent, "percent passing each sieve")->delimiter(',');
  cmd->add_option("--mass-g", options->mass_g, "specimen solid mass (g)")->required();
  cmd->add_option("--density-kg-m3", options->density_kg_m3, "particle density")->capture_default_str();
  cmd->add_option("--seed", options->seed, "packing seed for the size draw")->capture_default_str();
  cmd->add_option("--sampling", options->sampling, "stratified (default) or independent draws")
      ->check(CLI::IsMember({"stratified", "independent"}))->capture_default_str();
  cmd->add_flag("--json", options->json, "print one JSON object instead of a table");
  cmd->callback([options] { run(*options); });
}

}  // namespace ugm::apps
