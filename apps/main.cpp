// ugmcalib: calibration of a DEM model of aggregate crushing against confined compression tests.

#include <CLI/CLI.hpp>

#include <cstdlib>
#include <exception>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "apps/commands.hpp"
#include "calib/run_farm.hpp"
#include "core/build_version.hpp"
#ifdef UGM_HAVE_MPI
#include "calib/mpi_run_farm.hpp"
#endif

#ifdef UGM_HAVE_MPI
namespace {

// How long a worker rank may send nothing (no heartbeat) before rank 0 gives it up, when the job
// survives a rank (mpirun --enable-recovery): $UGMCALIB_MPI_LOST_AFTER_S, else 60 s.
double mpi_lost_after_s() {
  const char* given = std::getenv("UGMCALIB_MPI_LOST_AFTER_S");
  if (!given || !*given) return 60.0;
  char* end = nullptr;
  const double s = std::strtod(given, &end);
  if (*end != '\0' || !(s > 0.0))
    throw std::invalid_argument(std::string("UGMCALIB_MPI_LOST_AFTER_S '") + given + "': expected a number of seconds above 0");
  return s;
}

}  // namespace
#endif

int main(int argc, char** argv) {
  // Under mpirun, ranks 1..N-1 simulate what rank 0 hands out and never see the command line;
  // rank 0 runs the command as without MPI, its studies' runs going to them.
#ifdef UGM_HAVE_MPI
  std::optional<ugm::MpiSession> mpi;  // declared first: finalized after the farm has stopped the workers
#endif
  std::unique_ptr<ugm::RunFarm> farm;
#ifndef UGM_HAVE_MPI
  // Started as N ranks, a build without MPI would run the whole study N times into one database.
  for (const char* size : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* n = std::getenv(size); n && std::atoi(n) > 1) {
      std::cerr << "ugmcalib: error: started as " << n << " MPI ranks (" << size << "), but this ugmcalib was built without MPI "
                << "(UGM_MPI=OFF, or no libopenmpi-dev); rebuild with MPI, or run it without mpirun\n";
      return 1;
    }
#endif
#ifdef UGM_HAVE_MPI
  ugm::MpiRunFarm* mpi_farm = nullptr;
  try {
    if (ugm::started_by_mpi_launcher()) {
      mpi.emplace(argc, argv);
      if (mpi->rank() > 0) return ugm::serve_runs(*mpi);
      if (mpi->size() > 1) {
        auto f = std::make_unique<ugm::MpiRunFarm>(*mpi, ugm::MpiRunFarm::Settings{mpi_lost_after_s(), [](const std::string& line) {
                                                     std::cerr << line << "\n";
                                                   }});
        mpi_farm = f.get();
        farm = std::move(f);
      }
    }
  } catch (const std::exception& error) {
    std::cerr << "ugmcalib: error: " << error.what() << "\n";
    return 1;
  }
#endif
  CLI::App app{"ugmcalib: calibrate a DEM model of aggregate crushing in unbound granular materials\n"
               "against laterally confined uniaxial compression tests"};
  app.set_version_flag("--version", std::string("ugmcalib ") + ugm::build_version());
  app.require_subcommand(0, 1);
  // A worker given up (mpirun --enable-recovery) would hold MPI_Finalize's wait for ever.
  const auto finish = [&](int status) {
#ifdef UGM_HAVE_MPI
    if (mpi_farm && mpi_farm->lost_a_worker()) mpi->abandon();
#endif
    return status;
  };
  ugm::apps::add_gradation_command(app);
  ugm::apps::add_laws_command(app);
  ugm::apps::add_simulate_command(app);
  ugm::apps::add_prepare_command(app);
  ugm::apps::add_report_command(app, farm.get());
  ugm::apps::add_experiments_command(app);
  ugm::apps::add_synth_command(app);
  ugm::apps::add_runs_command(app);
  ugm::apps::add_fit_command(app, farm.get());
  ugm::apps::add_validate_command(app, farm.get());
  ugm::apps::add_diagnose_command(app, farm.get());
  ugm::apps::add_scatter_command(app, farm.get());
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  } catch (const std::exception& error) {
    std::cerr << "ugmcalib: error: " << error.what() << "\n";
#ifdef UGM_HAVE_MPI
    // The job is going down (a rank died): MPI_Finalize would wait for it.
    if (mpi_farm && mpi_farm->stopped()) {
      mpi->abandon();
      farm.reset();
      std::_Exit(1);
    }
#endif
    return finish(1);
  }
  if (argc == 1) std::cout << app.help();
  return finish(0);
}
