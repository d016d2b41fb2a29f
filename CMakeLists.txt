cmake_minimum_required(VERSION 3.16)
project(msd VERSION 0.1.0 LANGUAGES C)

set(MSD_MAX_LINKS 16 CACHE STRING "Largest number of links of a model (compile-time capacity)")
option(MSD_BUILD_TESTS "Build the test suites" ON)
option(MSD_BUILD_EXAMPLES "Build the examples" ON)
option(MSD_BUILD_TOOLS "Build the installed programs msd-sim, msd-mc, msd-mc-merge (tools/)" ON)
option(MSD_BUILD_BENCH "Build the benchmarks (never run by ctest)" ON)
option(MSD_WERROR "Treat warnings as errors" OFF)
option(MSD_BUILD_PYTHON "Build the Python package msd (python/; needs python3-dev, python3-numpy)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

include(GNUInstallDirs)

# Warnings used for every target of the project (zero warnings under gcc and clang).
set(MSD_WARNINGS -Wall -Wextra -Wpedantic -Wconversion -Wshadow)
if(MSD_WERROR)
  list(APPEND MSD_WARNINGS -Werror)
endif()
# Reproducible floating point: no fused multiply-add contraction, so results do not depend
# on the optimisation level or the compiler's choice of contraction.
set(MSD_FP_FLAGS -ffp-contract=off)
# gcc's vectoriser ignores -ffp-contract=off: its SLP pattern matcher (gcc 12) turns a
# rotation's c*x - s*y, s*x + c*y into one vfmaddsub on x86 with FMA (-march=native,
# -march=x86-64-v3, -mfma), in straight-line code and in loops alike, and the results differ
# in the last bits. Both vectorisers are off for gcc (measured faster, not slower: README,
# "Reproducibility"); each flag is named, since an explicit -ftree-slp-vectorize would survive
# -fno-tree-vectorize. clang honours -ffp-contract=off. Target options come after
# CMAKE_C_FLAGS, so a user's -ftree-*-vectorize or -ffp-contract=fast there cannot undo these.
include(CheckCCompilerFlag)
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  check_c_compiler_flag(-fno-tree-loop-vectorize MSD_HAVE_NO_TREE_LOOP_VECTORIZE)
  check_c_compiler_flag(-fno-tree-slp-vectorize MSD_HAVE_NO_TREE_SLP_VECTORIZE)
  if(MSD_HAVE_NO_TREE_LOOP_VECTORIZE)
    list(APPEND MSD_FP_FLAGS -fno-tree-loop-vectorize)
  endif()
  if(MSD_HAVE_NO_TREE_SLP_VECTORIZE)
    list(APPEND MSD_FP_FLAGS -fno-tree-slp-vectorize)
  endif()
endif()
# Flags under which the results are not reproducible (README "Reproducibility"): say so.
string(TOUPPER "${CMAKE_BUILD_TYPE}" MSD_BUILD_TYPE_UPPER)
set(MSD_USER_C_FLAGS "${CMAKE_C_FLAGS} ${CMAKE_C_FLAGS_${MSD_BUILD_TYPE_UPPER}}")
set(MSD_UNREPRODUCIBLE_FLAGS "-ffast-math|-Ofast|-funsafe-math-optimizations|-fassociative-math")
string(APPEND MSD_UNREPRODUCIBLE_FLAGS "|-freciprocal-math|-mfpmath=387")
if(MSD_USER_C_FLAGS MATCHES "(^| )(${MSD_UNREPRODUCIBLE_FLAGS})( |$)")
  message(WARNING "msd: '${CMAKE_MATCH_2}' in the C flags: results are no longer bit-identical "
                  "to other builds (README, Reproducibility)")
endif()

# The libraries (README, "Libraries"): three parts, each its own archive, and msd, their union.
#   msd_core      the flight core: libc and libm only, no stdio (tests/check_nm.cmake checks it)
#   msd_analysis  design-time analysis: linearisation, second-order form (uses core; the
#                 eigenvalues and SVD are in the core's linear-algebra room, src/linalg.c)
#   msd_urdf      URDF import and export, and the files they write (uses core)
#   msd           all three in one archive and one shared library (msd::msd, as before)
set(MSD_CORE_SOURCES
  src/status.c
  src/model.c
  src/frames.c
  src/state.c
  src/loads_input.c
  src/user_frames.c
  src/evaluate.c
  src/form.c
  src/rotation.c
  src/mass_properties.c
  src/mass_matrix.c
  src/articulated.c
  src/rates.c
  src/loads.c
  src/momenta.c
  src/derivatives.c
  src/integrate.c
  src/diagnostics.c
  src/work_access.c
  src/capture.c
  src/control.c
  src/gravity.c
  src/pose.c
  src/kinematics.c
  src/inverse_dynamics.c
  src/coriolis.c
  src/linalg.c)
set(MSD_ANALYSIS_SOURCES
  src/difference.c
  src/linearize.c
  src/step_jacobian.c
  src/linearize_exact.c
  src/second_order.c)
set(MSD_URDF_SOURCES
  src/urdf/load.c
  src/urdf/xml.c
  src/urdf/attribute.c
  src/urdf/number.c
  src/urdf/reader.c
  src/urdf/chain.c
  src/urdf/merge.c
  src/urdf/rpy.c
  src/urdf/message.c
  src/urdf/writer.c
  src/out_file.c)
set(MSD_SOURCES ${MSD_CORE_SOURCES} ${MSD_ANALYSIS_SOURCES} ${MSD_URDF_SOURCES})
file(GLOB MSD_PUBLIC_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/*.h)
find_library(MSD_LIBM m)

# Each part's objects are compiled once (position-independent, as the archive always was) and
# go into the part's archive and into the union.
function(msd_add_objects name)
  add_library(${name} OBJECT ${ARGN})
  target_include_directories(${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_definitions(${name} PUBLIC MSD_MAX_LINKS=${MSD_MAX_LINKS})
  target_compile_options(${name} PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
msd_add_objects(msd_core_objects ${MSD_CORE_SOURCES})
msd_add_objects(msd_analysis_objects ${MSD_ANALYSIS_SOURCES})
msd_add_objects(msd_urdf_objects ${MSD_URDF_SOURCES})

# msd_add_library(target type output_name export_name object_library... [USES library...])
function(msd_add_library name type output export)
  cmake_parse_arguments(arg "" "" "USES" ${ARGN})
  set(objects "")
  foreach(o ${arg_UNPARSED_ARGUMENTS})
    list(APPEND objects $<TARGET_OBJECTS:${o}>)
  endforeach()
  add_library(${name} ${type} ${objects})
  target_include_directories(${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_definitions(${name} PUBLIC MSD_MAX_LINKS=${MSD_MAX_LINKS})
  target_link_libraries(${name} PUBLIC ${arg_USES})
  if(MSD_LIBM)
    # by name, so the exported targets carry "m", not this machine's path to it (a consumer with
    # another sysroot, e.g. a cross build for a flight computer, finds its own)
    target_link_libraries(${name} PUBLIC m)
  endif()
  set_target_properties(${name} PROPERTIES OUTPUT_NAME ${output} EXPORT_NAME ${export}
    POSITION_INDEPENDENT_CODE ON VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
endfunction()

msd_add_library(msd_core STATIC msd_core core msd_core_objects)
msd_add_library(msd_analysis STATIC msd_analysis analysis msd_analysis_objects USES msd_core)
msd_add_library(msd_urdf STATIC msd_urdf urdf msd_urdf_objects USES msd_core)
set(MSD_ALL_OBJECTS msd_core_objects msd_analysis_objects msd_urdf_objects)
msd_add_library(msd_static STATIC msd msd ${MSD_ALL_OBJECTS})
msd_add_library(msd_shared SHARED msd msd_shared ${MSD_ALL_OBJECTS})
add_library(msd::core ALIAS msd_core)
add_library(msd::analysis ALIAS msd_analysis)
add_library(msd::urdf ALIAS msd_urdf)
add_library(msd::msd ALIAS msd_static)
add_library(msd::msd_shared ALIAS msd_shared)

# ---- install: targets, CMake package, pkg-config ----
install(TARGETS msd_core msd_analysis msd_urdf msd_static msd_shared EXPORT msdTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${MSD_PUBLIC_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT msdTargets NAMESPACE msd:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/msd)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/msdConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/msdConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/msd)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/msdConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/msdConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/msdConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/msd)
# pkg-config: msd-core, msd-analysis, msd-urdf (each Requires msd-core where it uses it) and msd
foreach(pc core analysis urdf)
  set(MSD_PC_NAME msd-${pc})
  set(MSD_PC_LIB msd_${pc})
  set(MSD_PC_REQUIRES msd-core)
  if(pc STREQUAL "core")
    set(MSD_PC_REQUIRES "")
    set(MSD_PC_DESCRIPTION "msd flight core: dynamics, integration, diagnostics (libc, libm, no stdio)")
  elseif(pc STREQUAL "analysis")
    set(MSD_PC_DESCRIPTION "msd design-time analysis: linearisation, second-order form, eigenvalues")
  else()
    set(MSD_PC_DESCRIPTION "msd URDF import and export")
  endif()
  configure_file(cmake/msd-part.pc.in ${CMAKE_CURRENT_BINARY_DIR}/msd-${pc}.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/msd-${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()
configure_file(cmake/msd.pc.in ${CMAKE_CURRENT_BINARY_DIR}/msd.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/msd.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(MSD_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(MSD_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(MSD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MSD_BUILD_PYTHON)
  add_subdirectory(python)
endif()
option(MSD_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
if(MSD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(MSD_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
