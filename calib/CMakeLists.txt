# Calibration layer: measured data bands, synthetic laboratory, objectives, optimisation, run
# database, scatter, diagnosis. It depends on core only (DEVELOPERS.md layout).
add_library(ugm_calib
  measured_band.cpp
  synthetic_lab.cpp)
target_link_libraries(ugm_calib PUBLIC ugm_core GSL::gsl)
