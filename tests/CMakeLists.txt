include(Catch)

# Every test_*.cpp here: a model variant's test is one new file, no list to edit.
file(GLOB unit_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(ugm_unit_tests ${unit_test_sources})
target_link_libraries(ugm_unit_tests PRIVATE ugm_calib Catch2::Catch2)
target_compile_definitions(ugm_unit_tests PRIVATE UGM_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
# Unity build, as the command line's (apps/CMakeLists.txt): Catch2's macros and nlohmann-json are
# instantiated once per batch, not once per file. Catch2's own main stays a file of its own.
set_target_properties(ugm_unit_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/test_main.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# Each TEST_CASE becomes one CTest test, so CI's output ends in CTest's summary.
# OMP_NUM_THREADS=1: ctest -j2 runs two tests at once on two cores, and two simulations with two
# OpenMP threads each spin waiting for cores the other holds (two 3 s runs took over 4 minutes;
# passive waiting instead slows tiny systems 20-fold). One thread per test keeps both cores busy;
# tests that ask for a thread count (bit-identical runs with 1 and 2 threads) still get it, and
# results do not depend on it.
set(test_environment "OMP_NUM_THREADS=1")
# --warn NoTests: a name CTest cannot pass through whole (a ";" splits it) matches no test case and
# fails instead of passing with nothing run.
# COST: the test command runs two tests at once (ctest -j2), and CTest starts the costliest first.
# A clean clone has no timings of its own, so the long simulations (the planted-effect diagnoses,
# 1-5 minutes each, then the [slow] fits) say so here; otherwise the last of them to start ran alone
# at the end while the other core idled. The specs split the cases without overlap.
# The two 8 x 8 joint designs are the longest (the wall friction 5-8 minutes, the two sizes 4-6): with
# one COST for every diagnosis the wall friction started eighth and ran alone for the last minute.
catch_discover_tests(ugm_unit_tests TEST_SPEC "[diagnosis][simulation][wall]" EXTRA_ARGS --warn NoTests
                     PROPERTIES ENVIRONMENT "${test_environment}" COST 4000)
catch_discover_tests(ugm_unit_tests TEST_SPEC "[diagnosis][simulation][size]~[wall]" EXTRA_ARGS --warn NoTests
                     PROPERTIES ENVIRONMENT "${test_environment}" COST 3000)
catch_discover_tests(ugm_unit_tests TEST_SPEC "[diagnosis][simulation]~[wall]~[size]" EXTRA_ARGS --warn NoTests
                     PROPERTIES ENVIRONMENT "${test_environment}" COST 1000)
catch_discover_tests(ugm_unit_tests TEST_SPEC "[slow]" EXTRA_ARGS --warn NoTests PROPERTIES ENVIRONMENT "${test_environment}" COST 100)
catch_discover_tests(ugm_unit_tests TEST_SPEC "~[slow]~[diagnosis],~[slow]~[simulation]" EXTRA_ARGS --warn NoTests
                     PROPERTIES ENVIRONMENT "${test_environment}")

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
add_test(NAME cli.gradation_rejects_too_many_particles
  COMMAND ${expect} 1 "--mass-g 1e\\+30: about .* particles; at most 200000 can be drawn" ${cli} gradation --fuller-mm 2,16 --mass-g 1e30)
add_test(NAME cli.unknown_option COMMAND ${expect} 109 "--no-such-option" ${cli} --no-such-option)
add_test(NAME cli.laws_figure
  COMMAND ${expect} 0 "normal_law.png" ${cli} laws --out ${CMAKE_CURRENT_BINARY_DIR}/laws_figure)

# simulate refuses bad input before any work, naming what is wrong.
set(mini ${CMAKE_CURRENT_SOURCE_DIR}/experiments/mini_equal)
add_test(NAME cli.simulate_rejects_nonpositive_E COMMAND ${expect} 1 "E_GPa = 0.*E > 0" ${cli} simulate --experiment ${mini} --E-GPa 0)
add_test(NAME cli.simulate_rejects_cw_above_one COMMAND ${expect} 1 "cw = 1.5.*0 < Cw <= 1" ${cli} simulate --experiment ${mini} --cw 1.5)
add_test(NAME cli.simulate_rejects_nonpositive_m COMMAND ${expect} 1 "m = -1.*m > 0" ${cli} simulate --experiment ${mini} --m -1)
add_test(NAME cli.simulate_rejects_negative_friction COMMAND ${expect} 1 "mu = -0.1.*mu >= 0" ${cli} simulate --experiment ${mini} --mu -0.1)
# Run options are checked before the run database is touched (EXPECT_NO_FILE: no database file).
set(opt_db ${CMAKE_CURRENT_BINARY_DIR}/option_checks/runs.sqlite)
foreach(case_and_pattern
    "speed_nan|105|--speed-mm-per-s nan|--speed-mm-per-s: value nan: expected a head speed in \\(0, 1000\\] mm/s"
    "speed_zero|105|--speed-mm-per-s 0|--speed-mm-per-s: value 0: expected a head speed in \\(0, 1000\\] mm/s\n"
    "speed_huge|105|--speed-mm-per-s 1e6|--speed-mm-per-s: value 1e6: expected a head speed"
    "target_inertial_number_high|105|--target-inertial-number 0.0009|--target-inertial-number: value 0.0009: expected an inertial number in \\(0, 0.0008\\]"
    "target_inertial_number_nan|105|--target-inertial-number nan|--target-inertial-number: value nan: expected an inertial number"
    "threads_zero|105|--threads 0|--threads: value 0: expected a whole number of threads >= 1"
    "time_step_safety|1|--time-step-safety 2|--time-step-safety 2: expected a fraction of the critical time step in \\(0, 1\\]"
    "cache_unwritable|1|--cache /proc/ugmcalib-no-cache|packing cache folder \\(--cache\\) '/proc/ugmcalib-no-cache' cannot be created")
  string(REPLACE "|" ";" parts "${case_and_pattern}")
  list(GET parts 0 case)
  list(GET parts 1 status)   # 105: CLI11's validation error; 1: ours
  list(GET parts 2 option)
  list(GET parts 3 pattern)
  separate_arguments(option_args UNIX_COMMAND "${option}")
  add_test(NAME cli.simulate_rejects_${case}
    COMMAND ${CMAKE_COMMAND} -E env EXPECT_NO_FILE=${opt_db} ${expect} ${status} "${pattern}"
            ${cli} simulate --experiment ${mini} --db ${opt_db} --quiet ${option_args})
endforeach()
# The cap is applied while the options are read: a bad second option ends the command before any
# simulation, which keeps the test from running on every core beside the other tests.
add_test(NAME cli.simulate_caps_threads
  COMMAND ${CMAKE_COMMAND} -E env EXPECT_NO_FILE=${opt_db} ${expect} 1 "warning: --threads 100000 is more than the [0-9]+ hardware threads; using [0-9]+.*--time-step-safety 2"
          ${cli} simulate --experiment ${mini} --db ${opt_db} --quiet --threads 100000 --time-step-safety 2)
add_test(NAME cli.simulate_records_a_fast_run_as_failed
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/not_quasi_static_test.sh ${cli} ${mini} ${CMAKE_CURRENT_BINARY_DIR}/not_quasi_static)
add_test(NAME cli.simulate_rejects_pmax_below_preload
  COMMAND ${expect} 1 "experiment.json: field 'test.pmax_kN': value 0.2.*preload"
          ${cli} simulate --experiment ${CMAKE_CURRENT_SOURCE_DIR}/experiments/mini_bad_pmax)
add_test(NAME cli.simulate_rejects_unknown_experiment COMMAND ${expect} 1 "unknown experiment 'no_such_test'" ${cli} simulate --experiment no_such_test)
add_test(NAME cli.simulate_mini_json
  COMMAND ${expect} 0 "\"n_particles\":[0-9]+.*\"bg_percent\".*\"particle_steps_per_s\""
          ${cli} simulate --experiment ${mini} --json --quiet --cache ${CMAKE_CURRENT_BINARY_DIR}/cli_cache --out ${CMAKE_CURRENT_BINARY_DIR}/cli_mini)

# `prepare`: a laboratory-like specimen, described; asked again, it comes from the cache. Bad
# preparation options are refused with the option and the value.
add_test(NAME cli.prepare_layered_json
  COMMAND ${expect} 0 "\"generator\":\"packing-v4\".*\"top_protrusion_mm\":[0-9.]+.*\"coordination_number\""
          ${cli} prepare --experiment ${mini} --layers 3 --levelling-plate-N 5 --handover-rms-speed-mm-per-s 0.1 --json --quiet
          --cache ${CMAKE_CURRENT_BINARY_DIR}/cli_prepare_cache)
add_test(NAME cli.prepare_rejects_zero_layers COMMAND ${expect} 105 "--layers: Value 0 not in range" ${cli} prepare --experiment ${mini} --layers 0)
add_test(NAME cli.prepare_rejects_bedding_without_plate
  COMMAND ${expect} 1 "bedding_load_N 1000: expected 0 without a levelling plate" ${cli} prepare --experiment ${mini} --bedding-load-kN 1 --levelling-plate-N 0
          --cache ${CMAKE_CURRENT_BINARY_DIR}/cli_prepare_cache)

# Every bad-input example of DATA.md: the message names the file, the field or line and the value,
# the exit status is 1, and nothing is written (the --plot target stays absent).
set(bad ${CMAKE_CURRENT_SOURCE_DIR}/experiments/bad)
foreach(case_and_pattern
    "missing_column|r1_curve.csv: line 1: header 'displacement_mm,load_kN' has no column 'force_kN'"
    "non_numeric|r1_curve.csv: line 4: column 'force_kN': value '2.1x' is not a number"
    "decreasing_displacement|r1_curve.csv: line 6: column 'displacement_mm': value 0.350 after 0.4"
    "negative_force|r1_curve.csv: line 3: column 'force_kN': value -0.500; expected a force >= 0"
    "sieve_lengths|experiment.json: field 'repetitions\\[0\\].sieve_after_g': 10 masses for 11 sieves"
    "mass_sum|experiment.json: field 'repetitions\\[0\\].sieve_after_g': masses sum to 1350 g.*1450 g.*within 1 %"
    "passing_decreases|experiment.json: field 'gradation.passing_percent\\[3\\]': value 40 after 60"
    "displacement_kind|experiment.json: field 'repetitions\\[0\\].curve.displacement': value \"stroke\"; expected \"piston\" or \"compression\""
    "path_escapes|experiment.json: field 'repetitions\\[0\\].curve.file': value \"../missing_column/r1_curve.csv\" leaves the experiment's folder"
    # Hardening (issue 13): ids that would name files outside the output folder or reach gnuplot
    # as syntax, masses and sizes the mould cannot hold, magnitudes no test reaches, silent misreads.
    "id_escapes|experiment.json: field 'id': value \"x/../../../../escaped\" cannot name the files made from it; expected .*letters, digits"
    "id_gnuplot|experiment.json: field 'id': value \"x' ; system\\(\"touch PWNED\"\\) ; '\" cannot name the files"
    "mass_overflow|experiment.json: field 'specimen.mass_g': value 1e\\+308 g: its solid volume inf cm3 does not fit the mould \\(1610 cm3\\) at a porosity of 0.3; expected at most 2987 g"
    "mass_too_large|experiment.json: field 'specimen.mass_g': value 15000 g: its solid volume 5660 cm3 does not fit the mould \\(1610 cm3\\).*at most 2987 g"
    "too_many_particles|experiment.json: field 'specimen.mass_g': value 1450 g with specimen.dem.diameter_mm 0.2 mm makes about 130627170 particles; expected at most 200000"
    "mass_json_overflow|experiment.json: not valid JSON \\(.*number overflow parsing '1e400'"
    "decimal_comma|r1_curve.csv: line 2: '0,000,1,000' has 4 fields; expected 2 as in the header"
    "duplicate_column|r1_curve.csv: line 1: column 3 'force_kN' repeats column 2"
    "force_magnitude|r1_curve.csv: line 3: column 'force_kN': value 1e306; expected at most 10000 kN"
    "displacement_magnitude|r1_curve.csv: line 3: column 'displacement_mm': value 1e308; expected a magnitude of at most 1000 mm"
    "negative_compliance|experiment.json: field 'test.machine_compliance_mm_per_N': value -8.22e-06 mm/N; expected a compliance >= 0"
    "duplicate_repetition_id|experiment.json: field 'repetitions\\[1\\].id': value \"r1\" is also the id of repetitions\\[0\\]"
    "duplicate_curve|experiment.json: field 'repetitions\\[1\\].curve.file': value \"r1_curve.csv\" is also the curve of repetitions\\[0\\]"
    "passing_above_100|experiment.json: field 'gradation.passing_percent\\[4\\]': value 120; expected 0 <= passing <= 100 %"
    "sieves_decrease|experiment.json: field 'gradation.sieves_mm\\[3\\]': value 8 mm; expected openings .* strictly increasing"
    "head_wider|experiment.json: field 'mould.head_diameter_mm': value 120 mm is wider than the mould")
  string(FIND "${case_and_pattern}" "|" bar)
  string(SUBSTRING "${case_and_pattern}" 0 ${bar} case)
  math(EXPR rest "${bar} + 1")
  string(SUBSTRING "${case_and_pattern}" ${rest} -1 pattern)
  set(plot ${CMAKE_CURRENT_BINARY_DIR}/bad_input_plots/${case}.png)
  add_test(NAME cli.experiments_rejects_${case}
    COMMAND ${CMAKE_COMMAND} -E env EXPECT_NO_FILE=${plot} ${expect} 1 "${bad}/${case}/${pattern}"
            ${cli} experiments show ${bad}/${case} --plot ${plot})
  add_test(NAME cli.synth_rejects_${case}
    COMMAND ${CMAKE_COMMAND} -E env EXPECT_NO_FILE=${CMAKE_CURRENT_BINARY_DIR}/bad_synth/${case} ${expect} 1 "${bad}/${case}/"
            ${cli} synth --experiment ${bad}/${case} --out ${CMAKE_CURRENT_BINARY_DIR}/bad_synth/${case} --quiet)
endforeach()
foreach(mode gnuplot_text path_id fifo bom_and_long_line compliance_warning)
  add_test(NAME hostile.${mode} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile_inputs_test.sh ${mode} ${cli}
                                         ${CMAKE_CURRENT_SOURCE_DIR}/experiments ${CMAKE_CURRENT_BINARY_DIR}/hostile_${mode})
endforeach()
add_test(NAME cli.experiments_list COMMAND ${expect} 0 "single_35kN +equal 13 mm spheres +35.0 +3 +synthetic"
         ${cli} experiments list --experiments-root ${PROJECT_SOURCE_DIR}/experiments)
add_test(NAME cli.experiments_show_handmade_json
  COMMAND ${expect} 0 "\"repetitions\": \\[.*\"id\": \"r1\".*\"bg_percent\": 4.27.*\"peak_force_kN\": 35.*\"max_compression_mm\""
          ${cli} experiments show ${CMAKE_CURRENT_SOURCE_DIR}/experiments/handmade_lab --json)
add_test(NAME cli.experiments_show_plot
  COMMAND ${expect} 0 "plot: .*handmade_band.png"
          ${cli} experiments show ${CMAKE_CURRENT_SOURCE_DIR}/experiments/handmade_lab --plot ${CMAKE_CURRENT_BINARY_DIR}/handmade_band.png)
# synth plants a variant: its parameter, set by name, is in the provenance that --regenerate reads.
add_test(NAME cli.synth_plants_a_variant
  COMMAND ${expect} 0 "\"beta\": -0.5,.*\"weakening\": \"size-dependent\""
          sh -c "${cli} synth --experiment ${mini} --repetitions 1 --weakening size-dependent --set beta=-0.5 --out ${CMAKE_CURRENT_BINARY_DIR}/synth_variant --cache ${CMAKE_CURRENT_BINARY_DIR}/synth_variant_cache --quiet && cat ${CMAKE_CURRENT_BINARY_DIR}/synth_variant/experiment.json")
add_test(NAME cli.simulate_refuses_a_parameter_its_variant_does_not_read
  COMMAND ${expect} 1 "beta = -0.5 belongs to weakening size-dependent" ${cli} simulate --experiment ${mini} --set beta=-0.5)
add_test(NAME cli.simulate_refuses_a_bad_assignment
  COMMAND ${expect} 1 "--set 'beta': expected NAME=VALUE" ${cli} simulate --experiment ${mini} --set beta)
add_test(NAME cli.synth_rejects_bad_parameter
  COMMAND ${CMAKE_COMMAND} -E env EXPECT_NO_FILE=${CMAKE_CURRENT_BINARY_DIR}/bad_synth/cw ${expect} 1 "cw = 0.*0 < Cw <= 1"
          ${cli} synth --experiment ${mini} --cw 0 --out ${CMAKE_CURRENT_BINARY_DIR}/bad_synth/cw --quiet)

# The run database across processes: concurrent writers, a killed simulation, reuse timing.
foreach(mode concurrent sigkill reuse first_use_race damaged read_only sql_limits)
  add_test(NAME db.${mode} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/db_process_tests.sh ${mode} ${cli} ${mini}
                                   ${CMAKE_CURRENT_BINARY_DIR}/db_${mode})
endforeach()
foreach(statement "DELETE FROM runs" "UPDATE runs SET cw = 1" "DROP TABLE runs" "ATTACH 'x.db' AS x" "SELECT 1; SELECT 2")
  string(MAKE_C_IDENTIFIER "${statement}" name)
  add_test(NAME cli.runs_sql_refuses_${name}
    COMMAND ${expect} 1 "refused: only one read-only SELECT" ${cli} runs sql --db ${CMAKE_CURRENT_BINARY_DIR}/db_reuse/runs.sqlite "${statement}")
  set_tests_properties(cli.runs_sql_refuses_${name} PROPERTIES DEPENDS db.reuse)
endforeach()

add_test(NAME cli.runs_sql_rejects_zero_timeout
  COMMAND ${expect} 105 "--timeout: value 0: expected a number > 0\nRun with" ${cli} runs sql --db ${CMAKE_CURRENT_BINARY_DIR}/db_reuse/runs.sqlite --timeout 0 "SELECT 1")
set_tests_properties(cli.runs_sql_rejects_zero_timeout PROPERTIES DEPENDS db.reuse)
# fit: bad input before any simulation, from the command line.
set(handmade ${CMAKE_CURRENT_SOURCE_DIR}/experiments/handmade_lab)
add_test(NAME cli.fit_rejects_start_outside_bounds
  COMMAND ${expect} 1 "E_GPa = 45 lies outside its bounds \\[50, 80\\]" ${cli} fit --experiment ${handmade} --bounds E=50:80 --db ${CMAKE_CURRENT_BINARY_DIR}/fit_bad.sqlite)
add_test(NAME cli.fit_rejects_unknown_algorithm
  COMMAND ${expect} 1 "--algorithm 'magic': unknown; expected one of bobyqa" ${cli} fit --experiment ${handmade} --algorithm magic --db ${CMAKE_CURRENT_BINARY_DIR}/fit_bad.sqlite)
add_test(NAME cli.fit_rejects_bad_jacobian_step
  COMMAND ${expect} 1 "--jacobian-step 0.8: expected a fraction of each value in \\(0, 0.5\\]" ${cli} fit --experiment ${handmade} --jacobian-step 0.8 --db ${CMAKE_CURRENT_BINARY_DIR}/fit_bad.sqlite)
# The default search is Gauss-Newton, but --global asks for a derivative-free one after it: BOBYQA
# (the unwritable --out stops the fit right after it says what it will do).
add_test(NAME cli.fit_global_searches_with_bobyqa
  COMMAND ${expect} 1 "with bobyqa after direct-l.*output folder '/proc/ugm-no-out' cannot be created" ${cli} fit --experiment ${handmade} --global --out /proc/ugm-no-out --db ${CMAKE_CURRENT_BINARY_DIR}/fit_bad.sqlite)
add_test(NAME cli.fit_searches_with_gauss_newton_by_default
  COMMAND ${expect} 1 "with gauss-newton, K = 8 seeds per point, at most 20 evaluations" ${cli} fit --experiment ${handmade} --out /proc/ugm-no-out --db ${CMAKE_CURRENT_BINARY_DIR}/fit_bad.sqlite)
add_test(NAME cli.fit_rejects_unknown_parameter
  COMMAND ${expect} 1 "unknown parameter 'youngs'" ${cli} fit --experiment ${handmade} --fit youngs --db ${CMAKE_CURRENT_BINARY_DIR}/fit_bad.sqlite)
add_test(NAME cli.fit_rejects_no_measurements
  COMMAND ${expect} 1 "mini_equal.*no repetitions" ${cli} fit --experiment ${mini} --db ${CMAKE_CURRENT_BINARY_DIR}/fit_bad.sqlite)
add_test(NAME cli.fit_rejects_zero_seeds
  COMMAND ${expect} 1 "--seeds 0: expected K >= 1" ${cli} fit --experiment ${handmade} --seeds 0 --db ${CMAKE_CURRENT_BINARY_DIR}/fit_bad.sqlite)
add_test(NAME cli.fit_rejects_other_model
  COMMAND ${expect} 1 "other_model.json.*unknown.*another model" ${cli} fit --experiment ${handmade} --params ${CMAKE_CURRENT_SOURCE_DIR}/experiments/other_model.json --db ${CMAKE_CURRENT_BINARY_DIR}/fit_bad.sqlite)
add_test(NAME cli.fit_rejects_unknown_procedure
  COMMAND ${expect} 1 "--procedure 'staged': unknown; expected joint or paper" ${cli} fit --experiment ${handmade} --procedure staged --db ${CMAKE_CURRENT_BINARY_DIR}/fit_bad.sqlite)
add_test(NAME cli.fit_paper_rejects_fit_list
  COMMAND ${expect} 1 "--procedure paper fits E_GPa, then sigma_w_MPa and cw" ${cli} fit --experiment ${handmade} --procedure paper --fit E --db ${CMAKE_CURRENT_BINARY_DIR}/fit_bad.sqlite)
add_test(NAME cli.fit_rejects_the_same_experiment_twice
  COMMAND ${expect} 1 "experiment handmade_lab is given twice" ${cli} fit --experiment ${handmade} --experiment ${handmade} --db ${CMAKE_CURRENT_BINARY_DIR}/fit_bad.sqlite)
add_test(NAME cli.fit_paper_rejects_several_experiments
  COMMAND ${expect} 1 "--procedure paper fits one experiment" ${cli} fit --experiment ${handmade} --experiment ${CMAKE_CURRENT_SOURCE_DIR}/experiments/mini_crush --procedure paper --db ${CMAKE_CURRENT_BINARY_DIR}/fit_bad.sqlite)
add_test(NAME cli.fit_rejects_unsafe_name
  COMMAND ${expect} 1 "--name '../x'.*expected 1 to 100 characters" ${cli} fit --experiment ${handmade} --name ../x --db ${CMAKE_CURRENT_BINARY_DIR}/fit_bad.sqlite)
add_test(NAME cli.fit_paper_rejects_initial_part_beyond_pmax
  COMMAND ${expect} 1 "--initial-part-kN 90: expected a force between the preload" ${cli} fit --experiment ${handmade} --procedure paper --initial-part-kN 90 --db ${CMAKE_CURRENT_BINARY_DIR}/fit_bad.sqlite)
add_test(NAME cli.simulate_rejects_other_model
  COMMAND ${expect} 1 "other_model.json.*another model" ${cli} simulate --experiment ${mini} --params ${CMAKE_CURRENT_SOURCE_DIR}/experiments/other_model.json --db ${CMAKE_CURRENT_BINARY_DIR}/fit_bad.sqlite)
add_test(NAME validate.repeat_simulates_nothing
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validate_test.sh ${cli} ${CMAKE_CURRENT_SOURCE_DIR}/experiments/mini_crush ${CMAKE_CURRENT_BINARY_DIR}/validate_work)
# A fit file from before issue 14 was fitted on packing-v2 specimens: validating on the default
# (laboratory-like) ones says so before anything runs (here the unwritable --out stops it there).
add_test(NAME cli.validate_warns_of_another_preparation
  COMMAND ${expect} 1 "warning: .*fit_handmade.json was fitted on specimens prepared as .*\"layers\":1.*validating on .*\"layers\":4"
          ${cli} validate --params ${CMAKE_CURRENT_SOURCE_DIR}/experiments/fit_handmade.json --experiment ${handmade} --out /proc/ugmcalib-no-out --db ${CMAKE_CURRENT_BINARY_DIR}/validate_prep.sqlite)
# A fit whose runs were controlled to another target inertial number: validate simulates so, says
# so, and warns when told another; a target that is no inertial number is refused by name.
add_test(NAME cli.validate_takes_the_fits_head_speed_control
  COMMAND ${expect} 1 "note: .*fit_slow_head.json was fitted with the head speed controlled to I = 0.000275; simulating so"
          ${cli} validate --params ${CMAKE_CURRENT_SOURCE_DIR}/experiments/fit_slow_head.json --experiment ${handmade} --out /proc/ugmcalib-no-out --db ${CMAKE_CURRENT_BINARY_DIR}/validate_prep.sqlite)
add_test(NAME cli.validate_warns_of_another_head_speed_control
  COMMAND ${expect} 1 "warning: .*fit_slow_head.json was fitted with the head speed controlled to I = 0.000275; simulating at --target-inertial-number 0.0004"
          ${cli} validate --params ${CMAKE_CURRENT_SOURCE_DIR}/experiments/fit_slow_head.json --experiment ${handmade} --target-inertial-number 0.0004 --out /proc/ugmcalib-no-out --db ${CMAKE_CURRENT_BINARY_DIR}/validate_prep.sqlite)
add_test(NAME cli.validate_rejects_a_bad_head_speed_target
  COMMAND ${expect} 1 "fit_bad_target.json: field 'target_inertial_number': expected an inertial number in \\(0, 0.0008\\], got \"fast\""
          ${cli} validate --params ${CMAKE_CURRENT_SOURCE_DIR}/experiments/fit_bad_target.json --experiment ${handmade} --db ${CMAKE_CURRENT_BINARY_DIR}/validate_bad.sqlite)
# `diagnose` refuses bad input before anything runs, naming it, and prints its plan of runs first.
set(record ${CMAKE_CURRENT_SOURCE_DIR}/experiments/fit_handmade_record.json)
add_test(NAME cli.diagnose_rejects_unknown_candidate
  COMMAND ${expect} 1 "--candidates: 'gravity' is no candidate of this fit; expected one of alpha, beta, max_fractures"
          ${cli} diagnose --params ${record} --experiment ${handmade} --candidates gravity --db ${CMAKE_CURRENT_BINARY_DIR}/diagnose_bad.sqlite)
add_test(NAME cli.diagnose_needs_the_calibration_experiment
  COMMAND ${expect} 1 "fit_handmade_record.json was fitted to handmade_lab: give it with --experiment"
          ${cli} diagnose --params ${record} --experiment ${CMAKE_SOURCE_DIR}/experiments/single_20kN --db ${CMAKE_CURRENT_BINARY_DIR}/diagnose_bad.sqlite)
add_test(NAME cli.diagnose_rejects_a_fit_file_without_a_record
  COMMAND ${expect} 1 "fit_handmade.json: field 'fitted' missing; expected a fit result file"
          ${cli} diagnose --params ${CMAKE_CURRENT_SOURCE_DIR}/experiments/fit_handmade.json --experiment ${handmade} --db ${CMAKE_CURRENT_BINARY_DIR}/diagnose_bad.sqlite)
add_test(NAME cli.diagnose_rejects_one_seed
  COMMAND ${expect} 1 "diagnosis: 1 seed pair \\(--seeds\\): at least 2 expected, since the seed scatter is part of every test's noise"
          ${cli} diagnose --params ${record} --experiment ${handmade} --seeds 1 --db ${CMAKE_CURRENT_BINARY_DIR}/diagnose_bad.sqlite)
add_test(NAME cli.diagnose_plan
  COMMAND ${expect} 0 "diagnosis plan: [0-9]+ parameter points, [0-9]+ DEM runs: 0 recorded, [0-9]+ to simulate, time unknown"
          ${cli} diagnose --params ${record} --experiment ${handmade} --plan --db ${CMAKE_CURRENT_BINARY_DIR}/diagnose_plan.sqlite)
add_test(NAME cli.validate_rejects_zero_seeds
  COMMAND ${expect} 1 "--seeds 0: expected K >= 1" ${cli} validate --params ${CMAKE_CURRENT_SOURCE_DIR}/experiments/fit_handmade.json --experiment ${handmade} --seeds 0 --db ${CMAKE_CURRENT_BINARY_DIR}/validate_bad.sqlite)
add_test(NAME cli.validate_rejects_no_measurements
  COMMAND ${expect} 1 "mini_equal: no repetitions" ${cli} validate --params ${CMAKE_CURRENT_SOURCE_DIR}/experiments/fit_handmade.json --experiment ${mini} --db ${CMAKE_CURRENT_BINARY_DIR}/validate_bad.sqlite)
add_test(NAME cli.validate_rejects_other_model
  COMMAND ${expect} 1 "other_model.json.*another model" ${cli} validate --params ${CMAKE_CURRENT_SOURCE_DIR}/experiments/other_model.json --experiment ${handmade} --db ${CMAKE_CURRENT_BINARY_DIR}/validate_bad.sqlite)
add_test(NAME scatter.study_and_reuse
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scatter_test.sh ${cli} ${CMAKE_CURRENT_SOURCE_DIR}/experiments/mini_crush ${CMAKE_CURRENT_BINARY_DIR}/scatter_work)
# A study that could not write its results would be left done with nothing on disk: the output
# folder is proven writable before the study begins (no study row, no database file).
add_test(NAME cli.scatter_rejects_unwritable_out
  COMMAND ${CMAKE_COMMAND} -E env EXPECT_NO_FILE=${CMAKE_CURRENT_BINARY_DIR}/scatter_unwritable.sqlite
          ${expect} 1 "output folder '/proc/ugmcalib-no-out' cannot be created"
          ${cli} scatter --experiment ${handmade} --seeds 2 --out /proc/ugmcalib-no-out --db ${CMAKE_CURRENT_BINARY_DIR}/scatter_unwritable.sqlite)
add_test(NAME cli.validate_rejects_unwritable_out
  COMMAND ${CMAKE_COMMAND} -E env EXPECT_NO_FILE=${CMAKE_CURRENT_BINARY_DIR}/validate_unwritable.sqlite
          ${expect} 1 "output folder '/proc/ugmcalib-no-out' cannot be created"
          ${cli} validate --params ${CMAKE_CURRENT_SOURCE_DIR}/experiments/fit_handmade.json --experiment ${handmade} --out /proc/ugmcalib-no-out --db ${CMAKE_CURRENT_BINARY_DIR}/validate_unwritable.sqlite)
add_test(NAME cli.scatter_rejects_one_seed
  COMMAND ${expect} 1 "--seeds 1: a scatter needs at least 2 seeds" ${cli} scatter --experiment ${handmade} --seeds 1 --db ${CMAKE_CURRENT_BINARY_DIR}/scatter_bad.sqlite)
add_test(NAME cli.scatter_rejects_unknown_vary
  COMMAND ${expect} 1 "--vary 'weather': expected strength, packing or both" ${cli} scatter --experiment ${handmade} --vary weather --db ${CMAKE_CURRENT_BINARY_DIR}/scatter_bad.sqlite)
if(UGM_WITH_MPI)
  # mpi.reference is the fit without MPI the others compare with, made once.
  foreach(mode reference same worker_killed_job_goes_on worker_killed_job_stops)
    add_test(NAME mpi.${mode} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.sh ${mode} ${cli} ${mini} ${MPIEXEC_EXECUTABLE}
                                          ${CMAKE_CURRENT_BINARY_DIR}/mpi_${mode} ${CMAKE_CURRENT_BINARY_DIR}/mpi_reference)
    if(mode STREQUAL reference)
      set_tests_properties(mpi.${mode} PROPERTIES ENVIRONMENT "${test_environment}" FIXTURES_SETUP mpi_reference)
    else()
      set_tests_properties(mpi.${mode} PROPERTIES ENVIRONMENT "${test_environment}" FIXTURES_REQUIRED mpi_reference)
    endif()
  endforeach()
endif()
add_test(NAME fit.resume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fit_resume_test.sh ${cli} ${mini} ${CMAKE_CURRENT_BINARY_DIR}/fit_resume)
add_test(NAME report.reproduction_rows_figures_reuse
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reproduction_test.sh ${cli} ${CMAKE_CURRENT_SOURCE_DIR}/experiments ${CMAKE_CURRENT_BINARY_DIR}/reproduction_work)
add_test(NAME cli.report_reproduction_rejects_one_sensitivity_seed
  COMMAND ${expect} 1 "--sensitivity-seeds 1: at least 2 expected" ${cli} report reproduction --params ${CMAKE_CURRENT_SOURCE_DIR}/experiments/fit_handmade.json --experiment ${handmade} --sensitivity-seeds 1 --db ${CMAKE_CURRENT_BINARY_DIR}/report_bad.sqlite)
add_test(NAME cli.report_reproduction_rejects_no_measurements
  COMMAND ${expect} 1 "mini_equal: no repetitions" ${cli} report reproduction --params ${CMAKE_CURRENT_SOURCE_DIR}/experiments/fit_handmade.json --experiment ${mini} --db ${CMAKE_CURRENT_BINARY_DIR}/report_bad.sqlite)
add_test(NAME cli.report_reproduction_rejects_fit_of_absent_experiment
  COMMAND ${expect} 1 "fitted on '.*', which is not among the report's experiments" ${cli} report reproduction --params ${CMAKE_CURRENT_SOURCE_DIR}/experiments/fit_handmade.json --experiment ${CMAKE_SOURCE_DIR}/experiments/single_20kN --db ${CMAKE_CURRENT_BINARY_DIR}/report_bad.sqlite)
add_test(NAME cli.report_reproduction_rejects_other_model
  COMMAND ${expect} 1 "other_model.json.*another model" ${cli} report reproduction --params ${CMAKE_CURRENT_SOURCE_DIR}/experiments/other_model.json --experiment ${handmade} --db ${CMAKE_CURRENT_BINARY_DIR}/report_bad.sqlite)

# The test command runs two tests at once (ctest -j2, README's "Two commands"). These kill a process
# at a moment they poll for, or race two processes against each other: they run alone, so that a
# neighbour's load cannot move the moment.
set_tests_properties(db.concurrent db.sigkill db.first_use_race fit.resume PROPERTIES RUN_SERIAL ON)
if(UGM_WITH_MPI)
  set_tests_properties(mpi.worker_killed_job_goes_on mpi.worker_killed_job_stops PROPERTIES RUN_SERIAL ON)
endif()

get_property(cli_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${cli_tests} PROPERTIES ENVIRONMENT "${test_environment}")
add_test(NAME scripts.parameter_sensitivity
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/parameter_sensitivity_test.sh ${cli} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/experiments/mini_crush ${CMAKE_CURRENT_BINARY_DIR}/sensitivity_work)
