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
  test_dem_physics.cpp)
target_link_libraries(ugm_unit_tests PRIVATE ugm_core Catch2::Catch2)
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
