# Benchmarks (never run by ctest). msd_bench times the library as built; msd_ops counts the
# floating-point operations of the same sources compiled with the counting plugin (bench/ops).
# Every program includes the fixture models from models/ (test_models.h). Three use the
# library's internals on purpose, and only they get src/ on their include path: msd_bench
# times the evaluation's stages one by one (msd_stage_* of src/stages.h), msd_ops reads the
# operation counters of the counting build (bench/ops), and msd_crossover builds the sources
# again with 64 links. The others use the public API only.
add_executable(msd_bench bench.c)
target_include_directories(msd_bench PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/models)
target_compile_options(msd_bench PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
target_link_libraries(msd_bench PRIVATE msd_static m)

# Peer comparison, only when MuJoCo is installed (Debian: libmujoco-dev).
# (Debian's mujocoConfig.cmake names a missing include directory, so find the files directly.)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  add_executable(msd_vs_mujoco mujoco_peer.c)
  target_include_directories(msd_vs_mujoco PRIVATE ${PROJECT_SOURCE_DIR}/models ${MUJOCO_INCLUDE_DIR})
  target_compile_options(msd_vs_mujoco PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
  target_link_libraries(msd_vs_mujoco PRIVATE msd_static ${MUJOCO_LIBRARY} m)
  # The same on trees with revolute and prismatic joints (bench/tree_models.h).
  add_executable(msd_vs_mujoco_tree tree_peer.c)
  target_include_directories(msd_vs_mujoco_tree PRIVATE ${PROJECT_SOURCE_DIR}/models ${MUJOCO_INCLUDE_DIR})
  target_compile_options(msd_vs_mujoco_tree PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
  target_link_libraries(msd_vs_mujoco_tree PRIVATE msd_static ${MUJOCO_LIBRARY} m)
  message(STATUS "MuJoCo found: building msd_vs_mujoco and msd_vs_mujoco_tree")
else()
  message(STATUS "MuJoCo not found: msd_vs_mujoco and msd_vs_mujoco_tree are not built (optional)")
endif()

# Instrumented build of the same sources: counts operations (bench/ops_count.c). The counting
# build (bench/ops) is added by tests/ already when the tests are built.
get_property(msd_ops_added GLOBAL PROPERTY MSD_OPS_ADDED)
if(NOT msd_ops_added)
  add_subdirectory(ops)
endif()
if(TARGET msd_counted)
  add_executable(msd_ops ops_count.c)
  target_include_directories(msd_ops PRIVATE ${PROJECT_SOURCE_DIR}/models)
  target_compile_options(msd_ops PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
  target_link_libraries(msd_ops PRIVATE msd_counted m)
endif()
list(TRANSFORM MSD_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/ OUTPUT_VARIABLE MSD_SOURCES_ABS)

# Cholesky against articulated rates on chains and (--trees) on trees, with room for 64 links
# (the library's sources built again with MSD_MAX_LINKS=64 for this program only).
add_executable(msd_crossover crossover.c ${MSD_SOURCES_ABS})
target_include_directories(msd_crossover PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src
                                                 ${PROJECT_SOURCE_DIR}/models)
target_compile_definitions(msd_crossover PRIVATE MSD_MAX_LINKS=64)
target_compile_options(msd_crossover PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
target_link_libraries(msd_crossover PRIVATE m)

# Bounded cost per step, a 10^7-step run, the cost of the control-design functions and of
# the derivatives (A, B and the step Jacobians against an evaluation).
foreach(prog bounded long_run design derivative_cost)
  add_executable(msd_${prog} ${prog}.c)
  target_include_directories(msd_${prog} PRIVATE ${PROJECT_SOURCE_DIR}/models)
  target_compile_options(msd_${prog} PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
  target_link_libraries(msd_${prog} PRIVATE msd_static m)
endforeach()
