# libFuzzer targets (clang only), tests/fuzz/README.md: the fast targets of the numeric API
# (fuzz_model, fuzz_state, fuzz_diagnostics, fuzz_derivatives, fuzz_step from fuzz_numeric.c;
# fuzz_kinematics, fuzz_jacobian, fuzz_mass_derivative, fuzz_coriolis, fuzz_inverse_dynamics,
# fuzz_linearize, fuzz_second_order, fuzz_matrix from fuzz_robotics.c), the all-in-one
# fuzz_numeric and fuzz_robotics, fuzz_urdf (bytes -> a URDF document) and fuzz_scenario
# (bytes -> an msd-sim scenario). Built only with MSD_FUZZ=ON and a clang C compiler.
#
# Two ways in:
#  - from the top-level project:  option(MSD_FUZZ ...) + add_subdirectory(tests/fuzz);
#  - standalone (what .ci/fuzz.sh does, whatever the top level contains):
#      CC=clang cmake -S tests/fuzz -B build-fuzz -DMSD_FUZZ=ON && cmake --build build-fuzz
# Either way the library's sources are compiled once more here, instrumented for coverage
# (-fsanitize=fuzzer-no-link) and with ASan + UBSan; the normal libraries are not touched.
# The library and the numeric harness are compiled without comparison tracing
# (-fno-sanitize-coverage=trace-cmp): its hooks on the loop bounds of numeric code took more
# than half of the run time, and their bytes are selectors, not keywords (README.md: speed).
cmake_minimum_required(VERSION 3.16)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(msd_fuzz LANGUAGES C)
  set(CMAKE_C_STANDARD 11)
  set(CMAKE_C_STANDARD_REQUIRED ON)
  set(CMAKE_C_EXTENSIONS OFF)
  option(MSD_FUZZ "Build the libFuzzer targets (clang only)" OFF)
  set(MSD_MAX_LINKS 16 CACHE STRING "Largest number of links of a model")
  get_filename_component(MSD_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
  # the library's source lists, read from the top-level set(MSD_<PART>_SOURCES ...) (core,
  # analysis, urdf: their union is the library); all of src/*.c and src/urdf/*.c if none can
  # be found
  file(READ ${MSD_ROOT}/CMakeLists.txt MSD_TOP)
  string(REGEX MATCHALL "set\\(MSD_[A-Z]+_SOURCES[^)]*\\)" MSD_MATCHES "${MSD_TOP}")
  set(MSD_FUZZ_LIB_SOURCES "")
  foreach(m ${MSD_MATCHES})
    string(REGEX REPLACE "[ \t\r\n]+" ";" MSD_LIST "${m}")
    foreach(f ${MSD_LIST})
      string(REPLACE ")" "" f "${f}")
      if(f MATCHES "^src/.*\\.c$")
        list(APPEND MSD_FUZZ_LIB_SOURCES ${MSD_ROOT}/${f})
      endif()
    endforeach()
  endforeach()
  if(NOT MSD_FUZZ_LIB_SOURCES)
    file(GLOB MSD_FUZZ_LIB_SOURCES ${MSD_ROOT}/src/*.c ${MSD_ROOT}/src/urdf/*.c)
  endif()
  set(MSD_FUZZ_WARNINGS -Wall -Wextra -Wpedantic -Wconversion -Wshadow)
else()
  set(MSD_ROOT ${PROJECT_SOURCE_DIR})
  list(TRANSFORM MSD_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/ OUTPUT_VARIABLE MSD_FUZZ_LIB_SOURCES)
  set(MSD_FUZZ_WARNINGS ${MSD_WARNINGS})
endif()

if(NOT MSD_FUZZ)
  return()
endif()
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(WARNING "MSD_FUZZ needs clang (libFuzzer); the C compiler is ${CMAKE_C_COMPILER_ID}: "
                  "no fuzz targets. Configure with CC=clang.")
  return()
endif()

set(MSD_FUZZ_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
set(MSD_FUZZ_FLAGS -g -O1 -ffp-contract=off ${MSD_FUZZ_SANITIZE})

# The library, instrumented.
add_library(msd_fuzz_lib STATIC ${MSD_FUZZ_LIB_SOURCES})
target_include_directories(msd_fuzz_lib PUBLIC ${MSD_ROOT}/include PRIVATE ${MSD_ROOT}/src)
target_compile_definitions(msd_fuzz_lib PUBLIC MSD_MAX_LINKS=${MSD_MAX_LINKS})
target_compile_options(msd_fuzz_lib PRIVATE ${MSD_FUZZ_WARNINGS} ${MSD_FUZZ_FLAGS}
                                            -fsanitize=fuzzer-no-link -fno-sanitize-coverage=trace-cmp)
target_link_libraries(msd_fuzz_lib PUBLIC m)

# The targets of the numeric API: fuzz_numeric.c and fuzz_robotics.c are compiled once each
# (their checks and one entry point per target); fuzz_entry.c, compiled per target with
# -DFZ_ENTRY=<entry point>, is its LLVMFuzzerTestOneInput.
set(MSD_FUZZ_NUMERIC_TARGETS fuzz_numeric fuzz_model fuzz_state fuzz_diagnostics
                             fuzz_derivatives fuzz_step)
set(MSD_FUZZ_ROBOTICS_TARGETS fuzz_robotics fuzz_kinematics fuzz_jacobian fuzz_mass_derivative
                              fuzz_coriolis fuzz_inverse_dynamics fuzz_linearize
                              fuzz_second_order fuzz_matrix)
foreach(family numeric robotics)
  add_library(msd_fuzz_${family} OBJECT fuzz_${family}.c)
  target_compile_options(msd_fuzz_${family} PRIVATE ${MSD_FUZZ_WARNINGS} ${MSD_FUZZ_FLAGS}
                                                    -fsanitize=fuzzer-no-link -fno-sanitize-coverage=trace-cmp)
  target_link_libraries(msd_fuzz_${family} PRIVATE msd_fuzz_lib)
  string(TOUPPER ${family} FAMILY)
  foreach(name ${MSD_FUZZ_${FAMILY}_TARGETS})
    string(REGEX REPLACE "^fuzz_" "fz_" entry ${name})
    add_executable(${name} fuzz_entry.c $<TARGET_OBJECTS:msd_fuzz_${family}>)
    target_compile_definitions(${name} PRIVATE FZ_ENTRY=${entry})
    target_compile_options(${name} PRIVATE ${MSD_FUZZ_WARNINGS} ${MSD_FUZZ_FLAGS}
                                           -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer ${MSD_FUZZ_SANITIZE})
    target_link_libraries(${name} PRIVATE msd_fuzz_lib)
  endforeach()
endforeach()

add_executable(fuzz_urdf fuzz_urdf.c)
target_compile_options(fuzz_urdf PRIVATE ${MSD_FUZZ_WARNINGS} ${MSD_FUZZ_FLAGS} -fsanitize=fuzzer)
target_link_options(fuzz_urdf PRIVATE -fsanitize=fuzzer ${MSD_FUZZ_SANITIZE})
target_link_libraries(fuzz_urdf PRIVATE msd_fuzz_lib)

# The msd-sim scenario parser.
add_executable(fuzz_scenario fuzz_scenario.c ${MSD_ROOT}/tools/msd_sim/scenario.c
                             ${MSD_ROOT}/tools/common/line_tokens.c)
target_include_directories(fuzz_scenario PRIVATE ${MSD_ROOT}/tools/msd_sim ${MSD_ROOT}/tools/common)
target_compile_options(fuzz_scenario PRIVATE ${MSD_FUZZ_WARNINGS} ${MSD_FUZZ_FLAGS}
                                             -fsanitize=fuzzer)
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer ${MSD_FUZZ_SANITIZE})
target_link_libraries(fuzz_scenario PRIVATE msd_fuzz_lib)

# Seeds for corpus_numeric/ and the corpora of the other targets of fuzz_numeric.c (a few
# structured inputs; the targets read any bytes).
add_executable(fuzz_numeric_seeds gen_numeric_seeds.c)
target_compile_options(fuzz_numeric_seeds PRIVATE ${MSD_FUZZ_WARNINGS})
# Seeds for corpus_robotics/ and those of the other targets of fuzz_robotics.c.
add_executable(fuzz_robotics_seeds gen_robotics_seeds.c)
target_compile_options(fuzz_robotics_seeds PRIVATE ${MSD_FUZZ_WARNINGS})

# The library bugs the fuzzers found before, fixed: the checks of the ctest
# fuzz_findings_stay_fixed, here with the sanitizers.
add_executable(repro_findings repro_findings.c)
target_include_directories(repro_findings PRIVATE ${MSD_ROOT}/tests/support ${MSD_ROOT}/tests
                                                  ${MSD_ROOT}/models ${MSD_ROOT}/src)
target_compile_options(repro_findings PRIVATE ${MSD_FUZZ_WARNINGS} ${MSD_FUZZ_FLAGS})
target_link_options(repro_findings PRIVATE ${MSD_FUZZ_SANITIZE})
target_link_libraries(repro_findings PRIVATE msd_fuzz_lib)
