# The installed programs: msd-sim (the command-line simulator), msd-mc and msd-mc-merge (Monte
# Carlo campaigns of msd-sim runs), with the GNU parallel and Slurm scripts of msd-mc.
#   tools/common/   what the programs share: their output files (tool_output.c) and the line
#                   tokenizer of their text formats (line_tokens.c)
#   tools/msd_sim/  msd-sim: scenario files (scenario.c), the simulation loop (sim_core.c)
#   tools/msd_mc/   msd-mc, msd-mc-merge: dispersion files and sampling (dispersion.c)
# msd-sim and msd-mc link the URDF part of the library (and with it the core); msd-mc-merge
# needs none. src/out_file.c (the library's own internal module) is compiled into each
# program, which then needs no unexported symbol of the shared library.
set(MSD_TOOL_COMMON_SOURCES ${PROJECT_SOURCE_DIR}/src/out_file.c
                            ${CMAKE_CURRENT_SOURCE_DIR}/common/tool_output.c)
set(MSD_TOOL_COMMON_INCLUDES ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/common)
set(MSD_TOOL_TOKENS_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/common/line_tokens.c)

# msd-sim: the command-line simulator (installed).
add_executable(msd-sim msd_sim/msd_sim.c msd_sim/scenario.c msd_sim/sim_core.c
               ${MSD_TOOL_TOKENS_SOURCES} ${MSD_TOOL_COMMON_SOURCES})
target_include_directories(msd-sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/msd_sim
                                           ${MSD_TOOL_COMMON_INCLUDES})
target_compile_options(msd-sim PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
target_link_libraries(msd-sim PRIVATE msd_urdf m)
install(TARGETS msd-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# msd-mc: Monte Carlo campaigns of msd-sim runs, and msd-mc-merge (installed, with the GNU
# parallel and Slurm scripts).
add_executable(msd-mc msd_mc/msd_mc.c msd_mc/dispersion.c msd_sim/scenario.c msd_sim/sim_core.c
               ${MSD_TOOL_TOKENS_SOURCES} ${MSD_TOOL_COMMON_SOURCES})
target_include_directories(msd-mc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/msd_sim
                                          ${CMAKE_CURRENT_SOURCE_DIR}/msd_mc
                                          ${MSD_TOOL_COMMON_INCLUDES})
target_compile_options(msd-mc PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
target_link_libraries(msd-mc PRIVATE msd_urdf m)
add_executable(msd-mc-merge msd_mc/msd_mc_merge.c ${MSD_TOOL_COMMON_SOURCES})
target_include_directories(msd-mc-merge PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/msd_mc
                                                ${MSD_TOOL_COMMON_INCLUDES})
target_compile_options(msd-mc-merge PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
target_link_libraries(msd-mc-merge PRIVATE m)
install(TARGETS msd-mc msd-mc-merge RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS msd_mc/run_parallel.sh msd_mc/campaign.sbatch
        DESTINATION ${CMAKE_INSTALL_DATADIR}/msd/msd_mc)
