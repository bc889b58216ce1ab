#pragma once
// A stand-in laboratory: runs the simulator on an experiment definition and writes what a lab
// would have measured, in the form of ../shared/DATA.md. Each repetition is its own specimen (its
// own packing seed, strength seed and weighed mass). The curve is written as a displacement-
// triggered logger writes it: raw piston position (compression plus machine deflection P C_m),
// uneven steps, load-cell noise, fixed decimals. The sieve masses come from the simulated gradation
// before and after the fractures, with a balance's rounding and a small sieving loss.
//
// Everything that made the data goes into `provenance.generator`, so `regenerate` rebuilds the
// dataset bit for bit from its own experiment.json (with the same physics version).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/simulation.hpp"

namespace ugm {

// How the stand-in laboratory measures. Defaults are those of a good lab (decisions in the README
// of experiments/): a 0.02 kN load-cell noise (0.04 % of a 50 kN cell, the grade of a class 0.5
// machine), a logger that writes every 0.005 mm of piston travel on average (steps uniform in
// 0.5-1.5 times that), 0.001 mm and 0.001 kN written, a 0.1 g balance, up to 0.3 % of the mass
// lost in sieving (spread over all fractions, so it does not bias Bg), portions weighed out within
// +-2 g of the nominal mass.
struct LabModel {
  std::uint64_t noise_seed = 1;
  double load_cell_noise_kN = 0.02;
  double mean_sample_step_mm = 0.005;
  double displacement_resolution_mm = 0.001;
  double force_resolution_kN = 0.001;
  double balance_resolution_g = 0.1;
  double sieving_loss_max_percent = 0.3;
  double mass_spread_g = 2.0;

  nlohmann::ordered_json to_json() const;
  static LabModel from_json(const nlohmann::json& j, const std::string& where);
};

struct SynthSpec {
  ModelParameters parameters;
  std::vector<std::uint64_t> packing_seeds;   // one per repetition
  std::vector<std::uint64_t> strength_seeds;  // same length
  LabModel lab;
  RunOptions run;                             // seeds in here are ignored; time step, speed, cache, threads used
};

// Default seeds of repetition k (1-based): packing 100 + k, strength 200 + k; never the seeds a fit
// uses by default (1..K), so a calibration never sees the very specimens that made its data.
SynthSpec default_synth_spec(int repetitions);

// Simulates each repetition on `definition` and writes the dataset folder `out` (experiment.json
// with the definition's fields, provenance and repetitions, plus rN_curve.csv). The folder appears
// whole or not at all; an existing one is replaced only once the new one is complete.
void synthesise(const Experiment& definition, const SynthSpec& spec, const std::filesystem::path& out,
                const SimulationHooks& hooks = {});

// The SynthSpec a synthetic dataset was made with, read back from its provenance (errors name the
// field). Together with the dataset's own definition fields it regenerates the dataset exactly.
SynthSpec synth_spec_from_provenance(const Experiment& dataset);

}  // namespace ugm
