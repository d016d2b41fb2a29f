# Examples: small programs that print CSV (see README.md).
add_executable(four_body four_body.c)
target_compile_options(four_body PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
target_link_libraries(four_body PRIVATE msd_static m)
