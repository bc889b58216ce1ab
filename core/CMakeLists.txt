# The DEM engine: physics only, no calibration code and no I/O (no files, hashes, caches or JSON:
# those are io/).
add_library(ugm_core
  contact_pair.cpp
  normal_law.cpp
  tangential_law.cpp
  hertz_mindlin_law.cpp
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
  particles.cpp
  mould.cpp
  cell_grid.cpp
  range_balancer.cpp
  spatial_order.cpp
  dem_system.cpp
  thread_tuner.cpp
  time_step.cpp
  porosity.cpp
  packing_descriptors.cpp
  strike_off.cpp
  specimen.cpp
  loading_protocol.cpp
  ${CMAKE_BINARY_DIR}/generated/build_version.cpp)
add_dependencies(ugm_core ugmcalib_version_stamp)
set_source_files_properties(${CMAKE_BINARY_DIR}/generated/build_version.cpp PROPERTIES GENERATED TRUE)
target_include_directories(ugm_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ugm_core PUBLIC Eigen3::Eigen GSL::gsl)
find_package(OpenMP REQUIRED)
target_link_libraries(ugm_core PUBLIC OpenMP::OpenMP_CXX)
