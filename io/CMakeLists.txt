# Between the engine and the calibration: files (experiment data, curves, atomic writes, VTK
# snapshots), content hashes, the packing cache, JSON, and `simulate` (one test from an experiment
# and model parameters, its packing from the cache). Depends on core only.
find_package(OpenSSL REQUIRED)
add_library(ugm_io
  atomic_file.cpp
  content_hash.cpp
  input_file.cpp
  curve_csv.cpp
  experiment.cpp
  packing_store.cpp
  vtk_snapshot.cpp
  model_parameters_json.cpp
  run_message.cpp
  simulation.cpp)
target_link_libraries(ugm_io PUBLIC ugm_core nlohmann_json::nlohmann_json OpenSSL::Crypto)
