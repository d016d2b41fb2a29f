# The operation-counting build (README "Benchmarks", bench/RESULTS.md "Operation counts").
# A gcc plugin (msd_ops_plugin.cc) inserts a counter increment before every floating-point
# operation of the code it compiles; msd_counted is the library's sources compiled with it
# (the same flags as the library otherwise, so the same bits: ctest
# ops_count_build_computes_same_bits). The library itself never sees the plugin.
# Added once, from tests/ or bench/ (whichever comes first). Needs gcc, g++ of the same version
# and gcc's plugin headers (Debian: apt-get install g++ gcc-12-plugin-dev); without them the
# counting targets are skipped with a message and everything else builds as usual.
set_property(GLOBAL PROPERTY MSD_OPS_ADDED ON)

set(msd_ops_missing "")
if(NOT CMAKE_C_COMPILER_ID STREQUAL "GNU")
  set(msd_ops_missing "gcc as the C compiler (it is ${CMAKE_C_COMPILER_ID})")
else()
  execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=plugin
                  OUTPUT_VARIABLE MSD_OPS_PLUGIN_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
  string(REGEX MATCH "^[0-9]+" msd_ops_major "${CMAKE_C_COMPILER_VERSION}")
  find_program(MSD_OPS_CXX NAMES g++-${msd_ops_major} g++)
  if(NOT EXISTS "${MSD_OPS_PLUGIN_DIR}/include/gcc-plugin.h")
    set(msd_ops_missing "gcc's plugin headers (apt-get install gcc-${msd_ops_major}-plugin-dev)")
  elseif(NOT MSD_OPS_CXX)
    set(msd_ops_missing "g++ (apt-get install g++-${msd_ops_major})")
  else()
    execute_process(COMMAND ${MSD_OPS_CXX} -dumpfullversion
                    OUTPUT_VARIABLE msd_ops_cxx_version OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT msd_ops_cxx_version VERSION_EQUAL CMAKE_C_COMPILER_VERSION)
      set(msd_ops_missing "a g++ of gcc's version ${CMAKE_C_COMPILER_VERSION} (${MSD_OPS_CXX} is ${msd_ops_cxx_version})")
    endif()
  endif()
endif()
if(msd_ops_missing)
  message(STATUS "msd: operation counting (msd_ops, ops_count tests) skipped: needs ${msd_ops_missing}")
  return()
endif()
message(STATUS "msd: operation counting with the gcc plugin (${MSD_OPS_PLUGIN_DIR})")

set(MSD_OPS_PLUGIN ${CMAKE_CURRENT_BINARY_DIR}/msd_ops_plugin.so)
add_custom_command(OUTPUT ${MSD_OPS_PLUGIN}
  COMMAND ${MSD_OPS_CXX} -shared -fPIC -fno-rtti -O2 -Wall -Wextra -Werror
          -I${MSD_OPS_PLUGIN_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/msd_ops_plugin.cc
          -o ${MSD_OPS_PLUGIN}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/msd_ops_plugin.cc
  COMMENT "Building the operation-counting gcc plugin")
add_custom_target(msd_ops_plugin DEPENDS ${MSD_OPS_PLUGIN})
set(MSD_OPS_FLAGS -fplugin=${MSD_OPS_PLUGIN})

# The library's sources, counted (plus the counters themselves).
if(NOT MSD_SOURCES)
  message(FATAL_ERROR "bench/ops: MSD_SOURCES (the library's sources, top-level CMakeLists.txt) is empty")
endif()
list(TRANSFORM MSD_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/ OUTPUT_VARIABLE msd_ops_sources)
set_source_files_properties(${msd_ops_sources} PROPERTIES OBJECT_DEPENDS ${MSD_OPS_PLUGIN})
add_library(msd_counted STATIC ${msd_ops_sources} msd_count.c)
add_dependencies(msd_counted msd_ops_plugin)
target_include_directories(msd_counted PUBLIC ${PROJECT_SOURCE_DIR}/include
                                              ${CMAKE_CURRENT_SOURCE_DIR}
                                       PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(msd_counted PUBLIC MSD_MAX_LINKS=${MSD_MAX_LINKS})
target_compile_options(msd_counted PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS} ${MSD_OPS_FLAGS})
target_link_libraries(msd_counted PUBLIC m)

# The check that the count misses nothing: a kernel written in every style the sources use,
# whose counts are derived by hand in count_check.c (and the same kernel with one operation
# planted, which must count exactly one more).
set_source_files_properties(count_check_kernel.c PROPERTIES
  COMPILE_OPTIONS "${MSD_OPS_FLAGS}" OBJECT_DEPENDS ${MSD_OPS_PLUGIN})
add_library(msd_count_check_planted OBJECT count_check_kernel.c)
add_dependencies(msd_count_check_planted msd_ops_plugin)
target_include_directories(msd_count_check_planted PRIVATE ${PROJECT_SOURCE_DIR}/include
                                                           ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(msd_count_check_planted PRIVATE MSD_MAX_LINKS=${MSD_MAX_LINKS}
                                                           MSD_COUNT_CHECK_PLANT)
target_compile_options(msd_count_check_planted PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
add_executable(ops_count_check count_check.c count_check_kernel.c msd_count.c
                               $<TARGET_OBJECTS:msd_count_check_planted>)
add_dependencies(ops_count_check msd_ops_plugin)
target_include_directories(ops_count_check PRIVATE ${PROJECT_SOURCE_DIR}/include
                                                   ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(ops_count_check PRIVATE MSD_MAX_LINKS=${MSD_MAX_LINKS})
target_compile_options(ops_count_check PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
target_link_libraries(ops_count_check PRIVATE m)
add_test(NAME ops_count_counts_every_operation COMMAND ops_count_check)
