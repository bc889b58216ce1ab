add_executable(ugmcalib
  main.cpp
  command_gradation.cpp
  command_laws.cpp
  command_simulate.cpp
  command_prepare.cpp
  run_outputs.cpp
  command_report.cpp
  command_report_reproduction.cpp
  reproduction_figures.cpp
  gnuplot_figure.cpp
  experiment_loading.cpp
  model_options.cpp
  command_synth.cpp
  command_experiments.cpp
  command_runs.cpp
  command_fit.cpp
  command_validate.cpp
  command_diagnose.cpp
  command_scatter.cpp)
target_link_libraries(ugmcalib PRIVATE ugm_calib CLI11::CLI11 nlohmann_json::nlohmann_json)
# Unity build (CI time): every command includes CLI11 and nlohmann-json, and instantiating them is
# most of each file's compile time (a precompiled header saved 1 s of 9); built in batches, they
# are instantiated once per batch.
set_target_properties(ugmcalib PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 10)
