// Which NLopt local search suits this problem: each of BOBYQA, Sbplx, COBYLA and Nelder-Mead fits
// E, sigma_w and Cw to the same data from the same start with the same K seeds and evaluation
// budget, and the program prints the objective each reaches, after how many evaluations it came
// within 5 % of its own best, its DEM runs and wall time, and (for synthetic data) how far each
// answer lies from the parameters that made the data, in standard errors. Not a test.
//
// usage: bench_fit_algorithms EXPERIMENT_DIR [K] [MAX_EVALS] [DATABASE]
//   The default experiment is synthesised on the spot from tests/experiments/mini_crush with
//   E 30 GPa, sigma_w 220 MPa, Cw 0.5 (the recovery test's truth).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "bench/machine_info.hpp"
#include "calib/calibration.hpp"
#include "calib/synthetic_lab.hpp"
#include "core/build_version.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  const fs::path scratch = fs::temp_directory_path() / "ugm_bench_fit_algorithms";
  fs::path experiment_dir = argc > 1 ? fs::path(argv[1]) : fs::path();
  const int seeds = argc > 2 ? std::atoi(argv[2]) : 4;
  const int max_evals = argc > 3 ? std::atoi(argv[3]) : 40;
  const fs::path database = argc > 4 ? fs::path(argv[4]) : scratch / "runs.sqlite";
  std::printf("machine: %s, %u hardware threads; build %s\n", ugm::bench::cpu_model().c_str(), std::thread::hardware_concurrency(),
              ugm::build_version());
  if (experiment_dir.empty()) {
    fs::create_directories(scratch);
    ugm::SynthSpec truth = ugm::default_synth_spec(4);
    truth.parameters.set("E_GPa", 30.0);
    truth.parameters.set("sigma_w_MPa", 220.0);
    truth.parameters.set("cw", 0.5);
    truth.run.cache_dir = scratch / "cache";
    experiment_dir = scratch / "data";
    if (!fs::exists(experiment_dir / "experiment.json"))
      ugm::synthesise(ugm::load_experiment(std::string(UGM_SOURCE_DIR) + "/tests/experiments/mini_crush"), truth, experiment_dir);
  }
  const ugm::Experiment data = ugm::load_experiment(experiment_dir.string());
  // Truth, when the data are synthetic: the generator's parameters.
  ugm::ModelParameters truth;
  bool known_truth = false;
  if (data.raw.contains("provenance") && data.raw["provenance"].contains("generator")) {
    truth = ugm::parameters_from_json(data.raw["provenance"]["generator"]["parameters"], "provenance.generator.parameters");
    known_truth = true;
  }
  // The database as the user named it; the default is a scratch file whose machine path means nothing elsewhere.
  const std::string database_text = argc > 4 ? std::string(argv[4]) : std::string("a scratch database in the temporary folder");
  std::printf("experiment %s, K = %d, at most %d evaluations, start at Table 3, database %s\n\n", data.id.c_str(), seeds, max_evals,
              database_text.c_str());
  std::printf("%-11s %9s %6s %13s %8s %8s  %-34s %s\n", "algorithm", "objective", "evals", "within 5 % at", "DEM runs", "wall s",
              "E GPa / sigma_w MPa / Cw", known_truth ? "|answer - truth| / se" : "");
  for (const char* algorithm : {"bobyqa", "sbplx", "cobyla", "neldermead"}) {
    ugm::FitSpec spec;
    spec.fit = {"E_GPa", "sigma_w_MPa", "cw"};
    spec.seeds = seeds;
    spec.max_evals = max_evals;
    spec.algorithm = algorithm;
    spec.run.cache_dir = scratch / "cache";
    std::vector<double> best_so_far;
    const auto start = std::chrono::steady_clock::now();
    const ugm::FitResult r = ugm::run_fit(database, data, spec, [&](const ugm::FitProgress& f) {
      if (f.stage == "local") best_so_far.push_back(f.best_objective);
    });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double best = r.json["objective"].get<double>();
    int within = 0;
    for (std::size_t k = 0; k < best_so_far.size(); ++k)
      if (best_so_far[k] <= 1.05 * best) {
        within = static_cast<int>(k + 1);
        break;
      }
    char answer[80];
    const auto& p = r.json["parameters"];
    std::snprintf(answer, sizeof answer, "%.1f / %.0f / %.3f", p["E_GPa"]["value"].get<double>(), p["sigma_w_MPa"]["value"].get<double>(),
                  p["cw"]["value"].get<double>());
    std::string distance;
    if (known_truth)
      for (const char* name : {"E_GPa", "sigma_w_MPa", "cw"}) {
        char text[32];
        if (p[name]["stderr"].is_null()) {
          std::snprintf(text, sizeof text, " n/i");
        } else {
          std::snprintf(text, sizeof text, " %.1f",
                        std::abs(p[name]["value"].get<double>() - truth.value(name)) / p[name]["stderr"].get<double>());
        }
        distance += text;
      }
    std::printf("%-11s %9.3f %6d %13d %8d %8.0f  %-34s%s\n", algorithm, best, r.evaluations, within, r.json["dem_runs"].get<int>(), wall, answer,
                distance.c_str());
    std::fflush(stdout);
  }
  return 0;
}
