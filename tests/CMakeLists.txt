include(Catch)

add_executable(ugm_unit_tests
  test_main.cpp
  test_normal_law.cpp
  test_tangential_law.cpp
  test_stiffness_bound.cpp
  test_weibull_failure.cpp
  test_gradation.cpp
  test_breakage.cpp
  test_model_registry.cpp
  test_dem_physics.cpp
  test_simulation.cpp
  test_time_step_seeds.cpp
  test_cell_grid.cpp)
target_link_libraries(ugm_unit_tests PRIVATE ugm_core Catch2::Catch2)
target_compile_definitions(ugm_unit_tests PRIVATE UGM_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
# Each TEST_CASE becomes one CTest test, so CI's output ends in CTest's summary.
catch_discover_tests(ugm_unit_tests)

# The command line, as a user meets it.
set(expect ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.sh)
set(cli $<TARGET_FILE:ugmcalib>)
add_test(NAME cli.version COMMAND ${expect} 0 "^ugmcalib ([0-9a-f]{7}|v?[0-9]|unknown)" ${cli} --version)
add_test(NAME cli.help COMMAND ${expect} 0 "gradation.*" ${cli} --help)
add_test(NAME cli.gradation_json
  COMMAND ${expect} 0 "\"n_particles\": 15532" ${cli} gradation --fuller-mm 2,16 --mass-g 1585 --json)
add_test(NAME cli.gradation_rejects_negative_mass
  COMMAND ${expect} 1 "--mass-g.*-5" ${cli} gradation --fuller-mm 2,16 --mass-g -5)
add_test(NAME cli.gradation_rejects_bad_table
  COMMAND ${expect} 1 "entry 2.*decrease" ${cli} gradation --sieves-mm 2,4,8 --passing-percent 0,60,50 --mass-g 100)
add_test(NAME cli.unknown_option COMMAND ${expect} 109 "--no-such-option" ${cli} --no-such-option)
add_test(NAME cli.laws_figure
  COMMAND ${expect} 0 "normal_law.png" ${cli} laws --out ${CMAKE_CURRENT_BINARY_DIR}/laws_figure)

# simulate refuses bad input before any work, naming what is wrong.
set(mini ${CMAKE_CURRENT_SOURCE_DIR}/experiments/mini_equal)
add_test(NAME cli.simulate_rejects_nonpositive_E COMMAND ${expect} 1 "E_GPa = 0.*E > 0" ${cli} simulate --experiment ${mini} --E-GPa 0)
add_test(NAME cli.simulate_rejects_cw_above_one COMMAND ${expect} 1 "cw = 1.5.*0 < cw <= 1" ${cli} simulate --experiment ${mini} --cw 1.5)
add_test(NAME cli.simulate_rejects_nonpositive_m COMMAND ${expect} 1 "m = -1.*m > 0" ${cli} simulate --experiment ${mini} --m -1)
add_test(NAME cli.simulate_rejects_negative_friction COMMAND ${expect} 1 "mu = -0.1.*mu >= 0" ${cli} simulate --experiment ${mini} --mu -0.1)
add_test(NAME cli.simulate_rejects_pmax_below_preload
  COMMAND ${expect} 1 "experiment.json: field 'test.pmax_kN': value 0.2.*preload"
          ${cli} simulate --experiment ${CMAKE_CURRENT_SOURCE_DIR}/experiments/mini_bad_pmax)
add_test(NAME cli.simulate_rejects_unknown_experiment COMMAND ${expect} 1 "unknown experiment 'no_such_test'" ${cli} simulate --experiment no_such_test)
add_test(NAME cli.simulate_mini_json
  COMMAND ${expect} 0 "\"n_particles\":[0-9]+.*\"bg_percent\".*\"particle_steps_per_s\""
          ${cli} simulate --experiment ${mini} --json --quiet --cache ${CMAKE_CURRENT_BINARY_DIR}/cli_cache --out ${CMAKE_CURRENT_BINARY_DIR}/cli_mini)
