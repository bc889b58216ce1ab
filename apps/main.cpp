// ugmcalib: calibration of a DEM model of aggregate crushing against confined compression tests.

#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <string>

#include "apps/commands.hpp"
#include "core/build_version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"ugmcalib: calibrate a DEM model of aggregate crushing in unbound granular materials\n"
               "against laterally confined uniaxial compression tests"};
  app.set_version_flag("--version", std::string("ugmcalib ") + ugm::build_version());
  app.require_subcommand(0, 1);
  ugm::apps::add_gradation_command(app);
  ugm::apps::add_laws_command(app);
  ugm::apps::add_simulate_command(app);
  ugm::apps::add_prepare_command(app);
  ugm::apps::add_report_command(app);
  ugm::apps::add_experiments_command(app);
  ugm::apps::add_synth_command(app);
  ugm::apps::add_runs_command(app);
  ugm::apps::add_fit_command(app);
  ugm::apps::add_validate_command(app);
  ugm::apps::add_diagnose_command(app);
  ugm::apps::add_scatter_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  } catch (const std::exception& error) {
    std::cerr << "ugmcalib: error: " << error.what() << "\n";
    return 1;
  }
  if (argc == 1) std::cout << app.help();
  return 0;
}
