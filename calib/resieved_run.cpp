#include "calib/resieved_run.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "core/fragment_model.hpp"
#include "core/model_registry.hpp"
#include "core/number_text.hpp"
#include "core/sieve_analysis.hpp"
#include "core/specimen.hpp"
#include "core/units.hpp"

namespace ugm {

namespace {

double sphere_volume_m3(double d) { return M_PI / 6.0 * d * d * d; }

// The after-test analysis: the intact part is the analysis before the test less the fractured
// particles in their own classes; the fractured ones go where `fragments` sends them, from k - 1
// classes below their own after k fractures (sieve_after_fracture's rule).
std::vector<double> after_percent(const RunResult& run, const SieveSet& sieves, double solid_volume_m3, const FragmentModel& fragments) {
  std::map<std::uint32_t, std::pair<double, int>> fractured;  // particle -> (diameter, fractures)
  for (const FractureRecord& f : run.fractures) {
    auto& entry = fractured[f.particle];
    entry.first = units::mm_to_m(f.diameter_mm);
    ++entry.second;
  }
  std::vector<double> after = run.retained_before_percent;
  SieveAnalysis moved{std::vector<double>(sieves.class_count(), 0.0)};
  for (const auto& [particle, entry] : fractured) {
    const auto [diameter, count] = entry;
    const double volume = sphere_volume_m3(diameter);
    const std::size_t own = sieves.size_class(diameter);
    after[own] -= 100.0 * volume / solid_volume_m3;
    if (static_cast<std::size_t>(count - 1) >= own)
      moved.class_volume_m3[0] += volume;
    else
      fragments.add_fragments(sieves, own - static_cast<std::size_t>(count - 1), volume, moved);
  }
  for (std::size_t c = 0; c < after.size(); ++c) after[c] += 100.0 * moved.class_volume_m3[c] / solid_volume_m3;
  return after;
}

}  // namespace

RunResult resieved(const Experiment& experiment, const RunResult& run, const ModelParameters& rule) {
  const ModelRegistry& registry = builtin_model_registry();
  std::vector<double> sieves_m;
  for (double s : run.sieves_mm) sieves_m.push_back(units::mm_to_m(s));
  const SieveSet sieves(sieves_m);
  const std::vector<double> diameters =
      specimen_diameters(specimen_for(experiment, run.parameters, run.options.packing_seed, run.options.preparation));
  double solid_volume_m3 = 0.0;
  for (double d : diameters) solid_volume_m3 += sphere_volume_m3(d);

  const std::string where = experiment.id + " run of packing seed " + std::to_string(run.options.packing_seed) + ", strength seed " +
                            std::to_string(run.options.strength_seed);
  if (diameters.size() != run.n_particles || run.retained_after_percent.size() != sieves.class_count())
    throw std::runtime_error(where + ": its record does not match its drawn specimen (" + std::to_string(run.n_particles) + " particles, " +
                             std::to_string(diameters.size()) + " drawn): it cannot be re-sieved");
  const auto own = registry.make_fragment_model(run.parameters.fragments, run.parameters.values_of(ModelRole::fragments));
  const std::vector<double> check = after_percent(run, sieves, solid_volume_m3, *own);
  double worst = 0.0;
  for (std::size_t c = 0; c < check.size(); ++c) worst = std::max(worst, std::abs(check[c] - run.retained_after_percent[c]));
  if (!(worst <= 1e-9))
    throw std::runtime_error(where + ": its own fragment rule gives its recorded sieve analysis only to " + number_text(worst, 3) +
                             " percent points: it cannot be re-sieved");

  RunResult out = run;
  out.parameters.fragments = rule.fragments;
  for (const auto& [name, value] : rule.values_of(ModelRole::fragments)) out.parameters.set(name, value);
  const auto fragments = registry.make_fragment_model(rule.fragments, rule.values_of(ModelRole::fragments));
  out.retained_after_percent = after_percent(run, sieves, solid_volume_m3, *fragments);
  out.bg_percent = breakage_index_percent(out.retained_before_percent, out.retained_after_percent);
  return out;
}

}  // namespace ugm
