# Calibration layer: objectives, optimisation, run database, scatter, diagnosis. It depends on core
# only. Its first sources arrive with the run database and fit issues; until then it is an interface
# target so apps already link through it and the dependency direction is fixed.
add_library(ugm_calib INTERFACE)
target_link_libraries(ugm_calib INTERFACE ugm_core)
