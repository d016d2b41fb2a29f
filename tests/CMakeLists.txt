# Tests: every tests/test_*.c is one ctest executable linked with the static library and,
# when present, the independent oracle (tests/oracle/, which shares no code with src/).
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
    target_include_directories(gen_four_body PRIVATE ${PROJECT_SOURCE_DIR}/examples)
    target_compile_options(gen_four_body PRIVATE ${MSD_TEST_FLAGS})
  endif()
endif()

file(GLOB MSD_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
if(NOT MSD_BUILD_EXAMPLES)
  # these drive the example programs (msd-sim, msd-mc)
  list(FILTER MSD_TEST_SOURCES EXCLUDE REGEX "test_(msd_sim|msd_mc)\\.c$")
endif()
foreach(src ${MSD_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  # src/ is visible so that a room's unit test may check its internals (test_model.c)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                             ${PROJECT_SOURCE_DIR}/examples ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(${name} PRIVATE ${MSD_TEST_FLAGS})
  target_compile_definitions(${name} PRIVATE
    MSD_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE msd_static Threads::Threads m)
  if(TARGET msd_oracle)
    target_link_libraries(${name} PRIVATE msd_oracle)
  endif()
  add_test(NAME ${name} COMMAND ${name})
endforeach()
# The nutation-damper example runs to its end (its physics: test_second_order).
if(TARGET nutation_damper)
  add_test(NAME example_nutation_damper_runs COMMAND nutation_damper)
  set_tests_properties(example_nutation_damper_runs PROPERTIES
    PASS_REGULAR_EXPRESSION "minor-axis spinner [^\n]*[(]unstable[)]" FAIL_REGULAR_EXPRESSION "failed")
endif()
if(TARGET msd-sim AND TARGET test_msd_sim)
  target_compile_definitions(test_msd_sim PRIVATE MSD_SIM_EXE="$<TARGET_FILE:msd-sim>")
  add_dependencies(test_msd_sim msd-sim)
  set_tests_properties(test_msd_sim PROPERTIES WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()

# Output files: every kind of target (test_output_files), and device nodes made with mknod
# (root only; skipped otherwise), each in its own directory under the build tree.
if(TARGET test_output_files)
  set_tests_properties(test_output_files PROPERTIES SKIP_RETURN_CODE 77)
  add_test(NAME test_output_files_devices COMMAND test_output_files devices)
  set_tests_properties(test_output_files_devices PROPERTIES SKIP_RETURN_CODE 77)
  if(TARGET msd-sim AND TARGET msd-mc AND TARGET msd-mc-merge)
    target_compile_definitions(test_output_files PRIVATE MSD_SIM_EXE="$<TARGET_FILE:msd-sim>"
      MSD_MC_EXE="$<TARGET_FILE:msd-mc>" MSD_MC_MERGE_EXE="$<TARGET_FILE:msd-mc-merge>"
      MSD_OUT_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/output_files_work")
    add_dependencies(test_output_files msd-sim msd-mc msd-mc-merge)
  endif()
endif()
if(TARGET test_out_file)
  target_compile_definitions(test_out_file PRIVATE
    MSD_OUT_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/out_file_work")
  # the test watches the temporary's mode at the moment it is given the old file's (GNU ld)
  if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
    target_link_options(test_out_file PRIVATE "-Wl,--wrap=fchmod")
    target_compile_definitions(test_out_file PRIVATE MSD_TEST_WRAP_FCHMOD=1)
  endif()
endif()

# The static library holds no heap calls and no mutable data (nm).
add_test(NAME library_has_no_heap_and_no_mutable_data
  COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:msd_static> -DNM=${CMAKE_NM}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_nm.cmake)

# Installed library usable by find_package(msd) and pkg-config.
add_test(NAME library_installs_and_is_found_by_cmake_and_pkg_config
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_check -DCC=${CMAKE_C_COMPILER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_install.cmake)

# The instrumented (operation-counting) build computes the same bits as the library.
add_executable(bits_print_plain bits_print.c)
target_include_directories(bits_print_plain PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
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
  target_include_directories(bits_print_counted PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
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
target_include_directories(bits_print_O0 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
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

# msd-mc: the sampler's unit test links its sources; the end-to-end tests run the programs.
if(TARGET test_msd_mc_dispersion)
  target_sources(test_msd_mc_dispersion PRIVATE ${PROJECT_SOURCE_DIR}/examples/msd_mc/dispersion.c
                                                ${PROJECT_SOURCE_DIR}/examples/msd_sim/scenario.c)
  target_include_directories(test_msd_mc_dispersion PRIVATE ${PROJECT_SOURCE_DIR}/examples/msd_sim
                                                            ${PROJECT_SOURCE_DIR}/examples/msd_mc)
endif()
if(TARGET test_msd_mc)
  set_tests_properties(test_msd_mc PROPERTIES SKIP_RETURN_CODE 77)
endif()
if(TARGET msd-mc AND TARGET msd-mc-merge AND TARGET msd-sim AND TARGET test_msd_mc)
  target_compile_definitions(test_msd_mc PRIVATE MSD_MC_EXE="$<TARGET_FILE:msd-mc>"
    MSD_MC_MERGE_EXE="$<TARGET_FILE:msd-mc-merge>" MSD_SIM_EXE="$<TARGET_FILE:msd-sim>"
    MSD_MC_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/msd_mc_work")
  add_dependencies(test_msd_mc msd-mc msd-mc-merge msd-sim)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/msd_mc_work)
endif()
if(TARGET msd-mc AND TARGET msd-mc-merge)
  # GNU parallel for real (skipped when it is not installed) and the Slurm array mapping
  add_test(NAME msd_mc_gnu_parallel_equals_serial
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/msd_mc_parallel.sh $<TARGET_FILE:msd-mc>
            $<TARGET_FILE:msd-mc-merge> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/msd_mc_parallel)
  set_tests_properties(msd_mc_gnu_parallel_equals_serial PROPERTIES SKIP_RETURN_CODE 77)
  add_test(NAME msd_mc_slurm_array_maps_tasks_to_shards
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/msd_mc_slurm.sh $<TARGET_FILE:msd-mc>
            $<TARGET_FILE:msd-mc-merge> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/msd_mc_slurm)
endif()

# The fuzzers' findings, fixed: each must now hold (tests/fuzz/repro_findings.c).
add_executable(fuzz_findings_stay_fixed fuzz/repro_findings.c)
target_include_directories(fuzz_findings_stay_fixed PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(fuzz_findings_stay_fixed PRIVATE ${MSD_TEST_FLAGS})
target_link_libraries(fuzz_findings_stay_fixed PRIVATE msd_static m)
add_test(NAME fuzz_findings_stay_fixed COMMAND fuzz_findings_stay_fixed)

# No script, test or build file writes to a device node (/dev/null included): CI runs as root.
add_test(NAME scripts_never_write_to_device_nodes
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_no_device_writes.sh ${PROJECT_SOURCE_DIR})

# Every "Eq. N" cited in src/ and include/ (and the README) is stated in docs/equations.md, or
# in the header the citation names (tests/check_equation_refs.sh; issue 13).
add_test(NAME equation_citations_resolve COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_equation_refs.sh ${PROJECT_SOURCE_DIR})
