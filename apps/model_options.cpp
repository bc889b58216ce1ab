#include "apps/model_options.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "io/atomic_file.hpp"
#include "core/model_registry.hpp"
#include "core/number_text.hpp"

namespace ugm::apps {

namespace {
std::string default_text(const ParameterDeclaration& d) {
  return number_text(d.default_value) + (d.unit.empty() ? "" : " " + d.unit);
}

std::string variant_list(const std::vector<VariantInfo>& variants) {
  std::string names;
  for (const auto& v : variants) names += (names.empty() ? "" : ", ") + v.name;
  return names;
}
}  // namespace

void add_model_parameter_option(CLI::App& cmd, ModelParameters& p, const std::string& name, const std::string& description) {
  const ParameterDeclaration* d = builtin_model_registry().find_parameter(name);
  if (!d) throw std::logic_error("add_model_parameter_option: " + name + " is not in the parameter table");
  cmd.add_option_function<double>(d->option_flag(), [&p, name = d->name](double v) { p.set(name, v); },
                                  (description.empty() ? d->meaning : description) + " (default " + default_text(*d) + ")");
}

void add_model_parameter_options(CLI::App& cmd, ModelParameters& p) {
  const ModelRegistry& registry = builtin_model_registry();
  // One flag per parameter of the table, each variant's own included (validate() refuses one that
  // the variants chosen do not read).
  for (const ParameterDeclaration& d : registry.all_parameters()) {
    const std::string owners = registry.is_base_parameter(d.name) ? "" : "; read by " + registry.declared_by(d.name);
    add_model_parameter_option(cmd, p, d.name, d.meaning + (d.unit.empty() ? "" : " (" + d.unit + ")") + ", " + d.expected() + owners);
  }
  cmd.add_option_function<std::vector<std::string>>(
         "--set",
         [&p](const std::vector<std::string>& assignments) {
           for (const std::string& text : assignments) {
             const auto eq = text.find('=');
             char* end = nullptr;
             const double v = eq == std::string::npos ? 0.0 : std::strtod(text.c_str() + eq + 1, &end);
             if (eq == std::string::npos || end == text.c_str() + eq + 1 || *end != '\0' || !std::isfinite(v))
               throw std::invalid_argument("--set '" + text.substr(0, 80) + "': expected NAME=VALUE, VALUE a finite number");
             p.set(text.substr(0, eq), v);
           }
         },
         "a parameter by its name or alias, NAME=VALUE (repeatable; the same as its own flag), e.g. --set beta=-0.5")
      ->type_name("NAME=VALUE");
  cmd.add_option("--failure", p.failure, "contact failure: " + variant_list(registry.failure_laws()))->capture_default_str();
  cmd.add_option("--weakening", p.weakening, "weakening after fracture: " + variant_list(registry.weakenings()))->capture_default_str();
  cmd.add_option("--fragments", p.fragments, "fragment model of the sieve analysis: " + variant_list(registry.fragment_models()))
      ->capture_default_str();
  cmd.add_option("--instrument", p.instrument, "how the record was taken: " + variant_list(registry.instruments()) +
                                               " (synth plants the instrument's error; a fit or validation reads the record through it)")
      ->capture_default_str();
  cmd.add_flag("!--no-breakage", p.breakage, "no contact ever fails (E alone shapes the curve)");
}

void add_threads_option(CLI::App& cmd, int& threads, const std::string& description) {
  cmd.add_option("--threads", threads, description)
      ->transform(CLI::Validator(
          [](std::string& text) -> std::string {
            long long n = 0;
            std::size_t used = 0;
            try {
              n = std::stoll(text, &used);
            } catch (const std::exception&) {
              used = 0;
            }
            if (used != text.size() || text.empty() || n < 1) return "value " + text.substr(0, 40) + ": expected a whole number of threads >= 1";
            const long long hardware = std::max(1u, std::thread::hardware_concurrency());
            if (n > hardware) {
              std::fprintf(stderr, "ugmcalib: warning: --threads %lld is more than the %lld hardware threads; using %lld\n", n, hardware, hardware);
              text = std::to_string(hardware);
            }
            return "";
          },
          "THREADS >= 1", "threads"));
}

namespace {
// A check for a finite number in (0, upper] that says so briefly (CLI11's own prints its range in
// 309 digits).
CLI::Validator number_in(double upper, const std::string& expected, const std::string& name) {
  return CLI::Validator(
      [upper, expected](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !std::isfinite(v) || !(v > 0.0) || v > upper)
          return "value " + text.substr(0, 40) + ": expected " + expected;
        return "";
      },
      name, name);
}
}  // namespace

void add_speed_option(CLI::App& cmd, double& speed_mm_per_s, const std::string& description) {
  cmd.add_option("--speed-mm-per-s", speed_mm_per_s, description)
      ->check(number_in(max_head_speed_mm_per_s, "a head speed in (0, " + number_text(max_head_speed_mm_per_s) + "] mm/s", "MM_PER_S"));
}

void add_target_inertial_number_option(CLI::App& cmd, double& target_inertial_number) {
  cmd.add_option("--target-inertial-number", target_inertial_number,
                 "the inertial number the controlled head speed aims at; lower keeps fracture cascades quasi-static at the cost of more steps")
      ->check(number_in(max_target_inertial_number, "an inertial number in (0, " + number_text(max_target_inertial_number) + "]", "I"))
      ->capture_default_str();
}

void add_preparation_options(CLI::App& cmd, PreparationSpec& preparation) {
  cmd.add_option("--layers", preparation.layers, "specimen filled in this many layers, each deposited and settled")
      ->check(CLI::Range(1, 50))
      ->capture_default_str();
  cmd.add_option_function<double>(
         "--levelling-plate-kPa", [&preparation](double v) { preparation.levelling_plate_kPa = v, preparation.levelling_plate_N = 0.0; },
         "pressure of the plate resting on the top while it settles (its underside: the porosity surface); 0: none (default " +
             number_text(preparation.levelling_plate_kPa) + ")")
      ->check(CLI::Range(0.0, 100.0));
  cmd.add_option_function<double>(
         "--levelling-plate-N", [&preparation](double v) { preparation.levelling_plate_N = v, preparation.levelling_plate_kPa = 0.0; },
         "the plate given by its weight instead of its pressure")
      ->check(CLI::Range(0.0, 1e4));
  cmd.add_option_function<double>(
         "--bedding-load-kN", [&preparation](double v) { preparation.bedding_load_N = 1e3 * v; },
         "with the plate: press it down with this load until the packing rests, then lift it (the porosity surface is under this load)")
      ->check(CLI::Range(0.0, 100.0));
  cmd.add_option("--fixed-deposition-friction", preparation.fixed_deposition_friction,
                 "deposit once with this mu_dep instead of tuning it to the target porosity; 0: tuned")
      ->check(CLI::Range(0.0, 0.7));
  cmd.add_option_function<double>(
         "--handover-rms-speed-mm-per-s", [&preparation](double v) { preparation.handover_rms_speed_m_per_s = v / 1e3; },
         "settle the packing until its RMS speed is below this before the head comes; 0: fixed relaxations only")
      ->check(CLI::Range(0.0, 100.0));
  cmd.add_option("--porosity-tolerance", preparation.porosity_tolerance,
                 "tune mu_dep until the porosity lies within this of the target")
      ->check(CLI::Range(5e-4, 0.05))
      ->capture_default_str();
  cmd.add_option("--stiffening-steps", preparation.stiffening_steps,
                 "each stiffening stage and last relaxation of the deposition runs until at rest, its RMS speed stops falling, or this many steps")
      ->check(CLI::Range(100, 1000000))
      ->capture_default_str();
  cmd.add_option("--stiffening-substages", preparation.stiffening_substages,
                 "each decade of the stiffening (deposition softening to the real law) in this many geometric steps, each relaxed")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd.add_option("--settling-drag-per-s", preparation.settling_drag_per_s,
                 "from the stiffening on, a viscous drag on every sphere (per s) that stops the small spheres flying across the voids; 0: none")
      ->check(CLI::Range(0.0, 1e5))
      ->capture_default_str();
  cmd.add_option("--strike-off", preparation.strike_off_fraction_of_largest_diameter,
                 "move the spheres whose top stands more than this fraction of the largest diameter above the median surface into the hollows; 0: none")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
}

void take_fits_speed_control(double fit_target_inertial_number, RunOptions& run, const std::string& fit_file) {
  if (run.target_inertial_number == fit_target_inertial_number) return;
  if (run.default_speed_control()) {
    run.target_inertial_number = fit_target_inertial_number;
    std::cerr << "note: " << fit_file << " was fitted with the head speed controlled to I = " << number_text(fit_target_inertial_number)
              << "; simulating so\n";
    return;
  }
  std::cerr << "warning: " << fit_file << " was fitted with the head speed controlled to I = " << number_text(fit_target_inertial_number)
            << "; simulating at --target-inertial-number " << number_text(run.target_inertial_number) << "\n";
}

CLI::Validator positive_number() { return number_in(HUGE_VAL, "a number > 0", "NUMBER > 0"); }

void check_run_options(const RunOptions& options) {
  options.validate();
  require_writable_folder(options.cache_dir, "packing cache folder (--cache)");
}

CompressionProgress progress_printer(std::chrono::steady_clock::time_point start, std::string prefix) {
  return [start, prefix](double fraction, const std::string& state) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (fraction < 0.01) {
      std::fprintf(stderr, "\r%s[%5.1f%%] %s, %.0f s, ETA --   ", prefix.c_str(), 100.0 * fraction, state.c_str(), elapsed);
      return;
    }
    const double eta = elapsed * (1.0 - fraction) / fraction;
    std::fprintf(stderr, "\r%s[%5.1f%%] %s, %.0f s, ETA %.0f s   ", prefix.c_str(), 100.0 * fraction, state.c_str(), elapsed, eta);
  };
}

}  // namespace ugm::apps
