# Tests: unit/ (one suite per room of src/), system/ (the whole library), tools/ (the
# programs); each suite is one ctest executable linked with the static library and, when
# present, the independent oracle (tests/oracle/, which shares no code with src/); support/
# is the test harness they share.
find_package(Threads REQUIRED)

set(MSD_TEST_FLAGS ${MSD_WARNINGS} ${MSD_FP_FLAGS})

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/oracle/oracle.c)
  add_library(msd_oracle STATIC oracle/oracle.c oracle/neweul.c)
  target_include_directories(msd_oracle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/oracle)
  target_compile_options(msd_oracle PRIVATE ${MSD_TEST_FLAGS})
  target_link_libraries(msd_oracle PUBLIC m)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/oracle/oracle_selfcheck.c)
    add_executable(oracle_selfcheck oracle/oracle_selfcheck.c)
    target_link_libraries(oracle_selfcheck PRIVATE msd_oracle)
    target_compile_options(oracle_selfcheck PRIVATE ${MSD_TEST_FLAGS})
    add_test(NAME oracle_selfcheck COMMAND oracle_selfcheck)
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regress/gen_four_body.c)
    # regenerates tests/regress/four_body_ref.csv (not run by ctest)
    add_executable(gen_four_body regress/gen_four_body.c)
    target_link_libraries(gen_four_body PRIVATE msd_oracle)
    target_include_directories(gen_four_body PRIVATE ${PROJECT_SOURCE_DIR}/models)
    target_compile_options(gen_four_body PRIVATE ${MSD_TEST_FLAGS})
  endif()
endif()

# msd_test_suite(<ctest name> <sources>): one executable, one ctest of the same name.
# Include paths: every suite sees include/ (through the library), support/, tests/ and models/
# (the fixtures); only the suites of internals see more, each named here: src/ for the unit
# suites of src/ rooms that check internals; the suites of the programs' own modules add
# tools/ below.
set(MSD_TESTS_OF_SRC_INTERNALS unit_model unit_out_file unit_linearize_exact)
function(msd_test_suite name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support
                                             ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/models)
  if(name IN_LIST MSD_TESTS_OF_SRC_INTERNALS)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  endif()
  target_compile_options(${name} PRIVATE ${MSD_TEST_FLAGS})
  target_compile_definitions(${name} PRIVATE
    MSD_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE msd_static Threads::Threads m)
  if(TARGET msd_oracle)
    target_link_libraries(${name} PRIVATE msd_oracle)
  endif()
  add_test(NAME ${name} COMMAND ${name})
endfunction()

# ---- unit/: one suite per room of src/ ----
msd_test_suite(unit_rotation unit/test_rotation.c)
msd_test_suite(unit_frames unit/test_frames.c)
msd_test_suite(unit_mass_properties unit/test_mass_properties.c)
msd_test_suite(unit_mass_matrix unit/test_mass_matrix.c)
msd_test_suite(unit_loads unit/test_loads.c)
msd_test_suite(unit_rates unit/test_rates.c)
msd_test_suite(unit_derivatives unit/test_derivatives.c)
msd_test_suite(unit_eigen unit/test_eigen.c)
msd_test_suite(unit_model unit/test_model.c)
msd_test_suite(unit_tree_model unit/test_tree_model.c)
msd_test_suite(unit_capture unit/test_capture.c)
msd_test_suite(unit_control unit/test_control.c)
msd_test_suite(unit_gravity_torque unit/test_gravity_torque.c)
msd_test_suite(unit_gravity_field unit/test_gravity_field.c)
msd_test_suite(unit_gravity_orbit unit/test_gravity_orbit.c)
msd_test_suite(unit_gravity_tangent unit/test_gravity_tangent.c)
msd_test_suite(unit_integrators unit/test_integrators.c)
msd_test_suite(unit_step_failures unit/test_step_failures.c)
msd_test_suite(unit_linearize unit/test_linearize.c)
msd_test_suite(unit_step_jacobian unit/test_step_jacobian.c)
msd_test_suite(unit_linearize_exact unit/test_linearize_exact.c)
msd_test_suite(unit_out_file unit/test_out_file.c)
msd_test_suite(unit_rates_methods unit/test_rates_methods.c)
msd_test_suite(unit_robotics unit/test_robotics.c)
msd_test_suite(unit_robotics_wheels unit/test_robotics_wheels.c)
msd_test_suite(unit_robotics_trees unit/test_robotics_trees.c)
msd_test_suite(unit_second_order unit/test_second_order.c)
msd_test_suite(unit_urdf_reader unit/test_urdf_reader.c)
msd_test_suite(unit_urdf_writer unit/test_urdf_writer.c)
msd_test_suite(unit_urdf_errors unit/test_urdf_errors.c)
msd_test_suite(unit_wheels unit/test_wheels.c)
msd_test_suite(unit_work_access unit/test_work_access.c)

# ---- system/: the whole library against oracles, laws, references and hostile input ----
msd_test_suite(system_aliasing system/test_aliasing.c)
msd_test_suite(system_bad_input_model system/test_bad_input_model.c)
msd_test_suite(system_bad_input_calls system/test_bad_input_calls.c)
msd_test_suite(system_bad_input_state system/test_bad_input_state.c)
msd_test_suite(system_bad_input_step system/test_bad_input_step.c)
msd_test_suite(system_bad_input_limits system/test_bad_input_limits.c)
msd_test_suite(system_boom_deploy system/test_boom_deploy.c)
msd_test_suite(system_closed_form system/test_closed_form.c)
msd_test_suite(system_conservation system/test_conservation.c)
msd_test_suite(system_extreme system/test_extreme.c)
msd_test_suite(system_four_body_regression system/test_four_body_regression.c)
msd_test_suite(system_no_heap system/test_no_heap.c)
msd_test_suite(system_oracle system/test_oracle.c)
msd_test_suite(system_orbit_form system/test_orbit_form.c)
msd_test_suite(system_resolved_rate system/test_resolved_rate.c)
msd_test_suite(system_second_order_oracle system/test_second_order_oracle.c)
msd_test_suite(system_threads system/test_threads.c)
msd_test_suite(system_clock system/test_clock.c)
add_test(NAME system_clock_1e7_steps COMMAND system_clock 10000000)
msd_test_suite(system_tree_oracle system/test_tree_oracle.c)
# The extended-precision reference (tests/oracle_xp/: long double, the model as given; no code
# shared with src/) on adversarial geometries (issue 15). The executable's default case count
# is small (valgrind runs it without arguments); ctest gives it the full count per category.
if(TARGET msd_oracle)
  add_library(msd_oracle_xp STATIC oracle_xp/xp_ref.c)
  target_include_directories(msd_oracle_xp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/oracle_xp)
  target_compile_options(msd_oracle_xp PRIVATE ${MSD_TEST_FLAGS})
  target_link_libraries(msd_oracle_xp PUBLIC msd_static m)
  add_executable(system_xp_oracle system/test_xp_oracle.c)
  target_include_directories(system_xp_oracle PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support
                                                      ${PROJECT_SOURCE_DIR}/models)
  target_compile_options(system_xp_oracle PRIVATE ${MSD_TEST_FLAGS})
  target_link_libraries(system_xp_oracle PRIVATE msd_oracle_xp msd_oracle msd_static m)
  add_test(NAME system_xp_oracle COMMAND system_xp_oracle 40)
  add_executable(system_linearize_xp system/test_linearize_xp.c)
  target_include_directories(system_linearize_xp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support
                                                         ${PROJECT_SOURCE_DIR}/models)
  target_compile_options(system_linearize_xp PRIVATE ${MSD_TEST_FLAGS})
  target_link_libraries(system_linearize_xp PRIVATE msd_oracle_xp msd_static m)
  add_test(NAME system_linearize_xp COMMAND system_linearize_xp)
endif()

# ---- tools/: the installed programs (msd-sim, msd-mc, msd-mc-merge) and their output ----
msd_test_suite(tools_msd_mc_dispersion tools/test_msd_mc_dispersion.c)
msd_test_suite(tools_output_files tools/test_output_files.c)
msd_test_suite(tools_line_tokens tools/test_line_tokens.c)
if(MSD_BUILD_TOOLS)
  # these drive the programs of tools/ (msd-sim, msd-mc)
  msd_test_suite(tools_msd_sim tools/test_msd_sim.c)
  msd_test_suite(tools_msd_mc tools/test_msd_mc.c)
  # msd-sim in orbit (issue 18): gravity, orbit, LVLH attitude, wheels, events, and
  # examples/leo_grapple.scn against the C example built to print msd-sim's columns with 17
  # digits (leo_grapple_exact: examples/leo_grapple.c with LEO_GRAPPLE_EXACT)
  msd_test_suite(tools_msd_sim_orbit tools/test_msd_sim_orbit.c)
  add_executable(leo_grapple_exact ${PROJECT_SOURCE_DIR}/examples/leo_grapple.c)
  target_compile_definitions(leo_grapple_exact PRIVATE LEO_GRAPPLE_EXACT
                             MSD_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
  target_include_directories(leo_grapple_exact PRIVATE ${PROJECT_SOURCE_DIR}/models)
  target_compile_options(leo_grapple_exact PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
  target_link_libraries(leo_grapple_exact PRIVATE msd_urdf m)
endif()

# The nutation-damper example runs to its end (its physics: unit_second_order).
if(TARGET nutation_damper)
  add_test(NAME example_nutation_damper_runs COMMAND nutation_damper)
  set_tests_properties(example_nutation_damper_runs PROPERTIES
    PASS_REGULAR_EXPRESSION "minor-axis spinner [^\n]*[(]unstable[)]" FAIL_REGULAR_EXPRESSION "failed")
endif()
# The tree examples run to their end with their claims in the summary: the momentum of the
# bodies' motion conserved to round-off (spacecraft_arrays_arm, two_arm_manipulator, the latter
# 14 joints deep at its own MSD_MAX_LINKS: examples/CMakeLists.txt), the spin rate on its closed
# form (boom_deploy; its physics: system_boom_deploy).
if(TARGET spacecraft_arrays_arm)
  add_test(NAME example_spacecraft_arrays_arm_conserves_momentum COMMAND spacecraft_arrays_arm)
  set_tests_properties(example_spacecraft_arrays_arm_conserves_momentum PROPERTIES
    PASS_REGULAR_EXPRESSION "drift [^\n]*: [0-9.]+e-1[3-7] arm moving, [0-9.]+e-1[3-7] arm still"
    FAIL_REGULAR_EXPRESSION "failed")
endif()
if(TARGET two_arm_manipulator)
  add_test(NAME example_two_arm_manipulator_conserves_momentum COMMAND two_arm_manipulator)
  set_tests_properties(example_two_arm_manipulator_conserves_momentum PROPERTIES
    PASS_REGULAR_EXPRESSION "depth 14 [^\n]*\n(.*\n)*[^\n]*drift up to [0-9.]+e-1[3-7] N m s"
    FAIL_REGULAR_EXPRESSION "failed|needs MSD_MAX_LINKS")
endif()
if(TARGET boom_deploy)
  add_test(NAME example_boom_deploy_follows_closed_form COMMAND boom_deploy)
  set_tests_properties(example_boom_deploy_follows_closed_form PROPERTIES
    PASS_REGULAR_EXPRESSION "largest difference [0-9.]+e-1[4-7] of w_0"
    FAIL_REGULAR_EXPRESSION "failed")
endif()
if(TARGET msd-sim AND TARGET tools_msd_sim)
  target_compile_definitions(tools_msd_sim PRIVATE MSD_SIM_EXE="$<TARGET_FILE:msd-sim>")
  add_dependencies(tools_msd_sim msd-sim)
  set_tests_properties(tools_msd_sim PROPERTIES WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()
if(TARGET msd-sim AND TARGET msd-mc AND TARGET tools_msd_sim_orbit)
  target_compile_definitions(tools_msd_sim_orbit PRIVATE MSD_SIM_EXE="$<TARGET_FILE:msd-sim>"
                             MSD_MC_EXE="$<TARGET_FILE:msd-mc>"
                             LEO_EXACT_EXE="$<TARGET_FILE:leo_grapple_exact>")
  add_dependencies(tools_msd_sim_orbit msd-sim msd-mc leo_grapple_exact)
  set_tests_properties(tools_msd_sim_orbit PROPERTIES WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()

# Output files: every kind of target (tools_output_files), and device nodes made with mknod
# (root only; skipped otherwise), each in its own directory under the build tree.
if(TARGET tools_output_files)
  set_tests_properties(tools_output_files PROPERTIES SKIP_RETURN_CODE 77)
  add_test(NAME tools_output_files_devices COMMAND tools_output_files devices)
  set_tests_properties(tools_output_files_devices PROPERTIES SKIP_RETURN_CODE 77)
  if(TARGET msd-sim AND TARGET msd-mc AND TARGET msd-mc-merge)
    target_compile_definitions(tools_output_files PRIVATE MSD_SIM_EXE="$<TARGET_FILE:msd-sim>"
      MSD_MC_EXE="$<TARGET_FILE:msd-mc>" MSD_MC_MERGE_EXE="$<TARGET_FILE:msd-mc-merge>"
      MSD_OUT_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/output_files_work")
    add_dependencies(tools_output_files msd-sim msd-mc msd-mc-merge)
  endif()
endif()
if(TARGET unit_out_file)
  target_compile_definitions(unit_out_file PRIVATE
    MSD_OUT_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/out_file_work")
  # the test watches the temporary's mode at the moment it is given the old file's (GNU ld)
  if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
    target_link_options(unit_out_file PRIVATE "-Wl,--wrap=fchmod")
    target_compile_definitions(unit_out_file PRIVATE MSD_TEST_WRAP_FCHMOD=1)
  endif()
endif()

# The static libraries hold no heap calls and no mutable data, the flight core no stdio, and
# each part needs the core only (nm).
add_test(NAME library_has_no_heap_and_no_mutable_data
  COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:msd_static> -DCORE=$<TARGET_FILE:msd_core>
          -DANALYSIS=$<TARGET_FILE:msd_analysis> -DURDF=$<TARGET_FILE:msd_urdf> -DNM=${CMAKE_NM}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_nm.cmake)

# Installed library usable by find_package(msd) and pkg-config.
set(MSD_INSTALLS_TOOLS OFF)
if(TARGET msd-sim AND TARGET msd-mc AND TARGET msd-mc-merge)
  set(MSD_INSTALLS_TOOLS ON)
endif()
add_test(NAME library_installs_and_is_found_by_cmake_and_pkg_config
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DTOOLS=${MSD_INSTALLS_TOOLS}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_check -DCC=${CMAKE_C_COMPILER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_install.cmake)

# The instrumented (operation-counting) build computes the same bits as the library.
add_executable(bits_print_plain bits_print.c)
target_include_directories(bits_print_plain PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/models)
target_compile_options(bits_print_plain PRIVATE ${MSD_TEST_FLAGS})
target_link_libraries(bits_print_plain PRIVATE msd_static m)
list(TRANSFORM MSD_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/ OUTPUT_VARIABLE MSD_TEST_SOURCES_ABS)
# (the counting build, bench/ops: needs gcc's plugin headers, else skipped with a message)
get_property(msd_ops_added GLOBAL PROPERTY MSD_OPS_ADDED)
if(NOT msd_ops_added)
  add_subdirectory(${PROJECT_SOURCE_DIR}/bench/ops ${PROJECT_BINARY_DIR}/bench/ops)
endif()
if(TARGET msd_counted)
  add_executable(bits_print_counted bits_print.c)
  target_include_directories(bits_print_counted PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/models)
  target_compile_options(bits_print_counted PRIVATE ${MSD_TEST_FLAGS})
  target_link_libraries(bits_print_counted PRIVATE msd_counted m)
  add_test(NAME ops_count_build_computes_same_bits
    COMMAND ${CMAKE_COMMAND} -DA=$<TARGET_FILE:bits_print_plain> -DB=$<TARGET_FILE:bits_print_counted>
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_outputs.cmake)
endif()

# Reproducibility across optimisation levels: the library's sources compiled at -O0 compute the
# same bits as the optimised library (both with -ffp-contract=off).
add_executable(bits_print_O0 bits_print.c ${MSD_TEST_SOURCES_ABS})
target_include_directories(bits_print_O0 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/models
                           ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(bits_print_O0 PRIVATE MSD_MAX_LINKS=${MSD_MAX_LINKS})
target_compile_options(bits_print_O0 PRIVATE ${MSD_TEST_FLAGS} -O0)
target_link_libraries(bits_print_O0 PRIVATE m)
add_test(NAME results_are_identical_at_O0_and_optimised
  COMMAND ${CMAKE_COMMAND} -DA=$<TARGET_FILE:bits_print_plain> -DB=$<TARGET_FILE:bits_print_O0>
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/O0
          -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_outputs.cmake)
# ... and the library built again with -O3 -march=native (FMA hardware; skipped without it)
# computes the same bits, with no FMA instruction in its objects (gcc 12's SLP vectoriser
# emitted vfmaddsub despite -ffp-contract=off).
add_test(NAME results_are_identical_at_march_native
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_native_flags.sh ${CMAKE_COMMAND}
          "${CMAKE_GENERATOR}" ${CMAKE_C_COMPILER} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/march_native $<TARGET_FILE:bits_print_plain> ${MSD_MAX_LINKS}
          ${CMAKE_OBJDUMP})
set_tests_properties(results_are_identical_at_march_native PROPERTIES SKIP_RETURN_CODE 77
  TIMEOUT 300)

# The exact bits of serial-chain results as the code computed them before the generalisation
# to trees (tests/regress/README.md: regenerate only with a stated reason in the commit).
add_executable(chain_bits regress/chain_bits.c)
target_include_directories(chain_bits PRIVATE ${PROJECT_SOURCE_DIR}/models)
target_compile_options(chain_bits PRIVATE ${MSD_TEST_FLAGS})
target_compile_definitions(chain_bits PRIVATE CHAIN_BITS_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
target_link_libraries(chain_bits PRIVATE msd_static m)
# The record holds N = 0..16: made with the default capacity only.
if(MSD_MAX_LINKS EQUAL 16)
  add_test(NAME chain_results_match_recorded_bits
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:chain_bits>
            -DRECORD=${CMAKE_CURRENT_SOURCE_DIR}/regress/chain_bits.txt
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/chain_bits_work
            -P ${CMAKE_CURRENT_SOURCE_DIR}/regress/compare_chain_bits.cmake)
else()
  message(STATUS "chain_results_match_recorded_bits not added: the record is of MSD_MAX_LINKS 16")
endif()

# msd-mc: the sampler's unit test links its sources; the end-to-end tests run the programs.
if(TARGET tools_msd_mc_dispersion)
  target_sources(tools_msd_mc_dispersion PRIVATE ${PROJECT_SOURCE_DIR}/tools/msd_mc/dispersion.c
                                                ${PROJECT_SOURCE_DIR}/tools/msd_sim/scenario.c
                                                ${PROJECT_SOURCE_DIR}/tools/common/line_tokens.c)
  target_include_directories(tools_msd_mc_dispersion PRIVATE ${PROJECT_SOURCE_DIR}/tools/msd_sim
                                                            ${PROJECT_SOURCE_DIR}/tools/msd_mc
                                                            ${PROJECT_SOURCE_DIR}/tools/common)
endif()
# The tools' one line tokenizer, alone and through both of its readers.
if(TARGET tools_line_tokens)
  target_sources(tools_line_tokens PRIVATE ${PROJECT_SOURCE_DIR}/tools/common/line_tokens.c
                                          ${PROJECT_SOURCE_DIR}/tools/msd_mc/dispersion.c
                                          ${PROJECT_SOURCE_DIR}/tools/msd_sim/scenario.c)
  target_include_directories(tools_line_tokens PRIVATE ${PROJECT_SOURCE_DIR}/tools/common
                                                      ${PROJECT_SOURCE_DIR}/tools/msd_sim
                                                      ${PROJECT_SOURCE_DIR}/tools/msd_mc)
endif()
if(TARGET tools_msd_mc)
  set_tests_properties(tools_msd_mc PROPERTIES SKIP_RETURN_CODE 77)
endif()
if(TARGET msd-mc AND TARGET msd-mc-merge AND TARGET msd-sim AND TARGET tools_msd_mc)
  target_compile_definitions(tools_msd_mc PRIVATE MSD_MC_EXE="$<TARGET_FILE:msd-mc>"
    MSD_MC_MERGE_EXE="$<TARGET_FILE:msd-mc-merge>" MSD_SIM_EXE="$<TARGET_FILE:msd-sim>"
    MSD_MC_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/msd_mc_work")
  add_dependencies(tools_msd_mc msd-mc msd-mc-merge msd-sim)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/msd_mc_work)
endif()
if(TARGET msd-mc AND TARGET msd-mc-merge)
  # GNU parallel for real (skipped when it is not installed) and the Slurm array mapping
  add_test(NAME msd_mc_gnu_parallel_equals_serial
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tools/msd_mc_parallel.sh $<TARGET_FILE:msd-mc>
            $<TARGET_FILE:msd-mc-merge> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/msd_mc_parallel)
  set_tests_properties(msd_mc_gnu_parallel_equals_serial PROPERTIES SKIP_RETURN_CODE 77)
  add_test(NAME msd_mc_slurm_array_maps_tasks_to_shards
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tools/msd_mc_slurm.sh $<TARGET_FILE:msd-mc>
            $<TARGET_FILE:msd-mc-merge> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/msd_mc_slurm)
endif()

# The fuzzers' findings, fixed: each must now hold (tests/fuzz/repro_findings.c).
add_executable(fuzz_findings_stay_fixed fuzz/repro_findings.c)
target_include_directories(fuzz_findings_stay_fixed PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support
                                                           ${CMAKE_CURRENT_SOURCE_DIR}
                                                           ${PROJECT_SOURCE_DIR}/models)
target_compile_options(fuzz_findings_stay_fixed PRIVATE ${MSD_TEST_FLAGS})
target_link_libraries(fuzz_findings_stay_fixed PRIVATE msd_static m)
add_test(NAME fuzz_findings_stay_fixed COMMAND fuzz_findings_stay_fixed)

# No script, test or build file writes to a device node (/dev/null included): CI runs as root.
add_test(NAME scripts_never_write_to_device_nodes
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_no_device_writes.sh ${PROJECT_SOURCE_DIR})

# Every "Eq. N" cited in src/ and include/ (and the README) is stated in docs/equations.md, or
# in the header the citation names (tests/check_equation_refs.sh; issue 13).
add_test(NAME equation_citations_resolve COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_equation_refs.sh ${PROJECT_SOURCE_DIR})

# The rooms of src/ (issue 13): no call circle between its files, no stage room calling the
# public API (.ci/check_rooms.sh, from the library's object files; the rooms: .ci/rooms.txt),
# and the check itself finds circles and such calls planted in tiny fixtures.
add_test(NAME src_rooms_have_no_call_circle_and_stage_rooms_call_no_public_api
  COMMAND sh ${PROJECT_SOURCE_DIR}/.ci/check_rooms.sh ${PROJECT_BINARY_DIR})
set_tests_properties(src_rooms_have_no_call_circle_and_stage_rooms_call_no_public_api PROPERTIES
  ENVIRONMENT NM=${CMAKE_NM})
add_test(NAME rooms_check_finds_planted_circles_and_api_calls
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_rooms_selftest.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/rooms_selftest ${CMAKE_C_COMPILER} ${CMAKE_NM})

# docs/architecture.md names every file of src/ and every public function in its room, and the
# README names no src/ file that is gone (tests/check_architecture.sh; issue 13).
add_test(NAME architecture_lists_every_room_and_public_function
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_architecture.sh ${PROJECT_SOURCE_DIR})

# The example's linear covariance (examples/covariance_propagation.c, msd_step_jacobians)
# against a 2000-run msd-mc campaign of the same manoeuvre and dispersions: every standard
# deviation and correlation within 5 of the campaign's standard errors
# (tests/tools/covariance_compare.py; Debian's python3 with numpy, skipped without numpy).
if(TARGET covariance_propagation AND TARGET msd-mc)
  if(EXISTS /usr/bin/python3)
    set(MSD_TEST_PYTHON /usr/bin/python3)
  else()
    find_program(MSD_TEST_PYTHON python3)
  endif()
  if(MSD_TEST_PYTHON)
    add_test(NAME covariance_propagation_agrees_with_monte_carlo
      COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tools/covariance_vs_monte_carlo.sh
              $<TARGET_FILE:covariance_propagation> $<TARGET_FILE:msd-mc> ${MSD_TEST_PYTHON}
              ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/covariance_vs_monte_carlo)
    set_tests_properties(covariance_propagation_agrees_with_monte_carlo PROPERTIES
      SKIP_RETURN_CODE 77)
  endif()
endif()
