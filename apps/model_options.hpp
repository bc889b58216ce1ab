#pragma once
// Command-line options shared by every command that simulates: the model parameters (in the units
// of their names) and a progress printer for stderr.

#include <chrono>
#include <string>

#include "io/simulation.hpp"

namespace CLI {
class App;
class Validator;
}

namespace ugm::apps {

// A flag per parameter of the registry's table (--E-GPa, --sigma-w-MPa, --cw, ..., each variant's
// own), --failure, --weakening, --fragments, --no-breakage.
void add_model_parameter_options(CLI::App& command, ModelParameters& parameters);
// One parameter's flag, for a command that takes only some (prepare: the frictions).
void add_model_parameter_option(CLI::App& command, ModelParameters& parameters, const std::string& name,
                                const std::string& description = "");

// --threads N: at least 1; above the hardware threads it is capped there with a warning on stderr
// (more threads than cores only wait for each other: 1000 made a 0.3 s run take a minute).
void add_threads_option(CLI::App& command, int& threads, const std::string& description);

// --speed-mm-per-s: a finite head speed in (0, max_head_speed_mm_per_s]; nan, 0 and 1e6 refused.
// --layers, --levelling-plate-N, --handover-rms-speed-mm-per-s: how the specimen is built.
void add_preparation_options(CLI::App& command, PreparationSpec& preparation);
void add_speed_option(CLI::App& command, double& speed_mm_per_s, const std::string& description);
// --target-inertial-number: what the controlled head speed aims at, in (0, max_target_inertial_number].
void add_target_inertial_number_option(CLI::App& command, double& target_inertial_number);

// A fit's runs were controlled to its own target inertial number: a command simulating at the fit
// (diagnose, validate) takes it where --target-inertial-number was left at the default, and warns
// where it was given another.
void take_fits_speed_control(double fit_target_inertial_number, RunOptions& run, const std::string& fit_file);

// A CLI11 check for a finite number > 0 whose message is short: CLI::PositiveNumber prints its
// range up to 1.8e308 in 309 digits.
CLI::Validator positive_number();

// Every run option checked, and the packing cache folder proven writable, before a command opens
// the run database: a bad option must not leave a `failed` row behind.
void check_run_options(const RunOptions& options);

// "[ 42.0%] state, 12 s, ETA 17 s" on one stderr line, rewritten in place.
CompressionProgress progress_printer(std::chrono::steady_clock::time_point start, std::string prefix = "");

}  // namespace ugm::apps
