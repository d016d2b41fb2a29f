# Examples: small programs that print CSV (see README.md).
add_executable(four_body four_body.c)
target_compile_options(four_body PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
target_link_libraries(four_body PRIVATE msd_static m)

# msd-sim: the command-line simulator (installed).
add_executable(msd-sim msd_sim/msd_sim.c msd_sim/scenario.c)
target_include_directories(msd-sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/msd_sim)
target_compile_options(msd-sim PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
target_link_libraries(msd-sim PRIVATE msd_static m)
install(TARGETS msd-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
