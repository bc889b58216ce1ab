add_executable(ugmcalib
  main.cpp
  command_gradation.cpp
  command_laws.cpp
  command_simulate.cpp
  run_outputs.cpp
  command_report.cpp
  command_report_reproduction.cpp
  reproduction_figures.cpp
  gnuplot_figure.cpp
  model_options.cpp
  command_synth.cpp
  command_experiments.cpp
  command_runs.cpp
  command_fit.cpp
  command_validate.cpp
  command_scatter.cpp)
target_link_libraries(ugmcalib PRIVATE ugm_calib CLI11::CLI11 nlohmann_json::nlohmann_json)
