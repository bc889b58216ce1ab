# Calibration layer: measured data bands, synthetic laboratory, run database, objectives,
# optimisation, scatter, diagnosis. It depends on io and core (DEVELOPERS.md layout).
find_package(SQLite3 REQUIRED)
find_package(NLopt REQUIRED)
add_library(ugm_calib
  measured_band.cpp
  instrument_reading.cpp
  synthetic_lab.cpp
  sqlite_handle.cpp
  run_database.cpp
  recorded_simulation.cpp
  run_queries.cpp
  objective.cpp
  joint_objective.cpp
  run_pool.cpp
  seed_runs.cpp
  box_search.cpp
  least_squares_search.cpp
  fit_uncertainty.cpp
  fit_file.cpp
  score_test.cpp
  misfit_signature.cpp
  resieved_run.cpp
  candidate_screening.cpp
  held_out_misfit.cpp
  diagnosis_verdict.cpp
  parameter_profile.cpp
  diagnosis.cpp
  calibration.cpp
  paper_procedure.cpp
  validation.cpp
  seed_scatter.cpp
  curve_scatter.cpp
  paper_findings.cpp
  paper_verdicts.cpp)
target_link_libraries(ugm_calib PUBLIC ugm_io GSL::gsl SQLite::SQLite3 NLopt::nlopt Eigen3::Eigen)

# Studies spread over MPI ranks (calib/mpi_run_farm.hpp), where the top level found MPI.
if(UGM_WITH_MPI)
  target_sources(ugm_calib PRIVATE mpi_run_farm.cpp)
  target_link_libraries(ugm_calib PUBLIC MPI::MPI_CXX)
  target_compile_definitions(ugm_calib PUBLIC UGM_HAVE_MPI=1)
endif()
# Unity build (CI time, as apps/CMakeLists.txt): nlohmann-json and Eigen instantiated once per batch.
# The results do not depend on it: no file's floating point is contracted or reassociated across
# files (-std=c++17, no -ffast-math), and the engine (core/) is built file by file.
set_target_properties(ugm_calib PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
