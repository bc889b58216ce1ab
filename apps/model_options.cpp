#include "apps/model_options.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>

#include "core/model_registry.hpp"

namespace ugm::apps {

void add_model_parameter_options(CLI::App& cmd, ModelParameters& p) {
  cmd.add_option("--E-GPa", p.E_GPa, "particle Young's modulus")->capture_default_str();
  cmd.add_option("--sigma-w-MPa", p.sigma_w_MPa, "Weibull stress")->capture_default_str();
  cmd.add_option("--cw", p.cw, "stiffness reduction after fracture, 0 < cw <= 1")->capture_default_str();
  cmd.add_option("--m", p.m, "Weibull modulus")->capture_default_str();
  cmd.add_option("--mu", p.mu, "particle-particle friction")->capture_default_str();
  cmd.add_option("--mu-wall", p.mu_wall, "particle-wall friction")->capture_default_str();
  cmd.add_option("--nu", p.nu, "Poisson ratio")->capture_default_str();
  const ModelRegistry registry = builtin_model_registry();
  std::string weakenings, fragments;
  for (const auto& v : registry.weakenings()) weakenings += (weakenings.empty() ? "" : ", ") + v.name;
  for (const auto& v : registry.fragment_models()) fragments += (fragments.empty() ? "" : ", ") + v.name;
  cmd.add_option("--weakening", p.weakening, "weakening after fracture: " + weakenings)->capture_default_str();
  cmd.add_option("--fragments", p.fragments, "fragment model of the sieve analysis: " + fragments)->capture_default_str();
  cmd.add_flag("!--no-breakage", p.breakage, "no contact ever fails (E alone shapes the curve)");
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
