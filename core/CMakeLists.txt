# The DEM engine: physics and simulation only, no calibration code (DEVELOPERS.md layout).
add_library(ugm_core
  contact_pair.cpp
  normal_law.cpp
  tangential_law.cpp
  stiffness_bound.cpp
  weibull_failure.cpp
  parameter_declaration.cpp
  sieve_analysis.cpp
  fragment_model.cpp
  weakening.cpp
  model_registry.cpp
  model_parameters.cpp
  volume_gradation.cpp
  number_distribution.cpp
  seeded_random.cpp
  atomic_file.cpp
  particles.cpp
  mould.cpp
  cell_grid.cpp
  dem_system.cpp
  time_step.cpp
  porosity.cpp
  packing_descriptors.cpp
  strike_off.cpp
  specimen.cpp
  input_file.cpp
  curve_csv.cpp
  experiment.cpp
  compression_test.cpp
  content_hash.cpp
  packing_store.cpp
  simulation.cpp
  vtk_snapshot.cpp
  ${CMAKE_BINARY_DIR}/generated/build_version.cpp)
add_dependencies(ugm_core ugmcalib_version_stamp)
set_source_files_properties(${CMAKE_BINARY_DIR}/generated/build_version.cpp PROPERTIES GENERATED TRUE)
target_include_directories(ugm_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ugm_core PUBLIC Eigen3::Eigen GSL::gsl nlohmann_json::nlohmann_json)
find_package(OpenMP REQUIRED)
find_package(OpenSSL REQUIRED)
target_link_libraries(ugm_core PUBLIC OpenSSL::Crypto)
target_link_libraries(ugm_core PUBLIC OpenMP::OpenMP_CXX)
