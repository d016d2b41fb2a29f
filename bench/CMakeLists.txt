# Benchmarks (never run by ctest). msd_bench times the library as built; msd_ops counts the
# floating-point operations of the same sources compiled with MSD_COUNT_OPS.
add_executable(msd_bench bench.c)
target_include_directories(msd_bench PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(msd_bench PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
target_link_libraries(msd_bench PRIVATE msd_static m)
