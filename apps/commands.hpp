#pragma once
// Each subcommand of `ugmcalib` registers itself on the top-level CLI11 app.

namespace CLI {
class App;
}
namespace ugm {
class RunFarm;
}

namespace ugm::apps {

void add_gradation_command(CLI::App& app);
void add_laws_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_report_command(CLI::App& app, RunFarm* farm = nullptr);
void add_reproduction_report(CLI::App& report, RunFarm* farm = nullptr);  // `report reproduction`, under `report`
void add_synth_command(CLI::App& app);
void add_experiments_command(CLI::App& app);
void add_runs_command(CLI::App& app);
// The studies: `farm`, when given (under mpirun), simulates their runs on the worker ranks.
void add_fit_command(CLI::App& app, RunFarm* farm = nullptr);
void add_validate_command(CLI::App& app, RunFarm* farm = nullptr);
void add_diagnose_command(CLI::App& app, RunFarm* farm = nullptr);
void add_scatter_command(CLI::App& app, RunFarm* farm = nullptr);
void add_prepare_command(CLI::App& app);

}  // namespace ugm::apps
