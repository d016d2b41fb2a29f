# Examples: small demo programs that print CSV (see README.md). The fixture models they share
# with the tests are in models/; the installed programs (msd-sim, msd-mc) are in tools/.
include_directories(${PROJECT_SOURCE_DIR}/models)
# Each example links the library part it uses (README, "Libraries"): four_body the flight core
# alone, nutation_damper the analysis, the examples that load URDF files the URDF part.
add_executable(four_body four_body.c)
target_compile_options(four_body PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
target_link_libraries(four_body PRIVATE msd_core m)

# The NEWEUL note's nutation-damper satellite (msd_second_order_form and the simulation).
add_executable(nutation_damper nutation_damper.c)
target_compile_options(nutation_damper PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
target_link_libraries(nutation_damper PRIVATE msd_analysis m)

# Trees (msd_model_build_tree): a spacecraft with solar-array drives, an antenna gimbal and an
# arm; a boom deploying on a spinner (prismatic joints; its closed form: tests/system).
foreach(ex spacecraft_arrays_arm boom_deploy)
  add_executable(${ex} ${ex}.c)
  target_compile_options(${ex} PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
  target_link_libraries(${ex} PRIVATE msd_core m)
endforeach()

# two_arm_manipulator has 21 links, more than the default capacity (MSD_MAX_LINKS 16). When the
# build's MSD_MAX_LINKS is below 21, the core's sources are compiled a second time for this
# example alone, with MSD_MAX_LINKS = MSD_TWO_ARM_MAX_LINKS, into msd_core_two_arm (not
# installed, not used by anything else: the libraries, tests and other examples keep
# MSD_MAX_LINKS); the definition is PUBLIC, so the example is compiled with the same value, and
# it checks MSD_CAPACITY_OK() at run time. With -DMSD_MAX_LINKS=21 or more it links msd_core.
set(MSD_TWO_ARM_MAX_LINKS 24 CACHE STRING "MSD_MAX_LINKS of two_arm_manipulator (>= 21)")
if(MSD_MAX_LINKS GREATER_EQUAL 21)
  set(two_arm_core msd_core)
else()
  if(MSD_TWO_ARM_MAX_LINKS LESS 21)
    message(FATAL_ERROR "MSD_TWO_ARM_MAX_LINKS must be at least 21 (the example has 21 links)")
  endif()
  list(TRANSFORM MSD_CORE_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/ OUTPUT_VARIABLE two_arm_sources)
  add_library(msd_core_two_arm STATIC ${two_arm_sources})
  target_include_directories(msd_core_two_arm PUBLIC ${PROJECT_SOURCE_DIR}/include
                                              PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(msd_core_two_arm PUBLIC MSD_MAX_LINKS=${MSD_TWO_ARM_MAX_LINKS})
  target_compile_options(msd_core_two_arm PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
  target_link_libraries(msd_core_two_arm PUBLIC m)
  set(two_arm_core msd_core_two_arm)
endif()
add_executable(two_arm_manipulator two_arm_manipulator.c)
target_compile_options(two_arm_manipulator PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
target_link_libraries(two_arm_manipulator PRIVATE ${two_arm_core} m)

# Examples that load URDF models from models/ (the fixtures shared with the tests).
foreach(ex free_floating_7dof grapple_13 realtime_loop leo_grapple resolved_rate)
  add_executable(${ex} ${ex}.c)
  target_compile_definitions(${ex} PRIVATE MSD_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
  target_compile_options(${ex} PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
  target_link_libraries(${ex} PRIVATE msd_urdf m)
endforeach()

# covariance_propagation: the linear covariance of an msd-mc campaign's initial dispersions
# through its run (msd_step_jacobians), with msd-mc's own set-up, sampling and step schedule
# (the sources of tools/msd_sim and tools/msd_mc's dispersion file, compiled in); its check
# against the campaign: tests/tools/covariance_vs_monte_carlo.sh.
set(tools_dir ${PROJECT_SOURCE_DIR}/tools)
add_executable(covariance_propagation covariance_propagation.c ${tools_dir}/msd_sim/sim_core.c
               ${tools_dir}/msd_sim/scenario.c ${tools_dir}/msd_mc/dispersion.c
               ${tools_dir}/common/line_tokens.c ${tools_dir}/common/tool_output.c
               ${PROJECT_SOURCE_DIR}/src/out_file.c)
target_include_directories(covariance_propagation PRIVATE ${tools_dir}/msd_sim ${tools_dir}/msd_mc
                                                          ${tools_dir}/common ${PROJECT_SOURCE_DIR}/src)
target_compile_options(covariance_propagation PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
target_link_libraries(covariance_propagation PRIVATE msd_urdf msd_analysis m)

# Plots (when gnuplot is installed): `cmake --build build --target plots` runs the examples and
# writes PNG files into build/examples/plots.
find_program(GNUPLOT gnuplot)
if(GNUPLOT)
  set(plot_dir ${CMAKE_CURRENT_BINARY_DIR}/plots)
  set(pngs "")
  foreach(ex four_body free_floating_7dof grapple_13 leo_grapple resolved_rate nutation_damper
             spacecraft_arrays_arm boom_deploy two_arm_manipulator)
    add_custom_command(OUTPUT ${plot_dir}/${ex}.png
      COMMAND ${CMAKE_COMMAND} -E make_directory ${plot_dir}
      COMMAND sh -c "$<TARGET_FILE:${ex}> > ${plot_dir}/${ex}.csv"
      COMMAND ${GNUPLOT} -e "csv='${plot_dir}/${ex}.csv'" -e "png='${plot_dir}/${ex}.png'"
              ${CMAKE_CURRENT_SOURCE_DIR}/plots/${ex}.gp
      DEPENDS ${ex} ${CMAKE_CURRENT_SOURCE_DIR}/plots/${ex}.gp
      COMMENT "plot ${ex}" VERBATIM)
    list(APPEND pngs ${plot_dir}/${ex}.png)
  endforeach()
  add_custom_target(plots DEPENDS ${pngs})
  # The grapple Monte Carlo campaign (examples/campaign_grapple/run.sh: 1000 runs, about 3 CPU
  # minutes, GNU parallel on every core, with the programs of tools/): writes
  # build/examples/campaign_grapple/, with campaign.csv, summary.txt and campaign_grapple.png.
  # Not part of `all`.
  if(TARGET msd-mc AND TARGET msd-mc-merge)
    add_custom_target(campaign_grapple
      COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/campaign_grapple/run.sh ${PROJECT_BINARY_DIR}
              ${CMAKE_CURRENT_BINARY_DIR}/campaign_grapple
      DEPENDS msd-mc msd-mc-merge VERBATIM)
    # The LEO capture campaign (examples/campaign_leo/run.sh: 500 runs of leo_grapple.scn with
    # the target's tumble rate and the capture time dispersed, about 1 CPU minute): writes
    # build/examples/campaign_leo/ with campaign.csv, summary.txt and campaign_leo.png.
    add_custom_target(campaign_leo
      COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/campaign_leo/run.sh ${PROJECT_BINARY_DIR}
              ${CMAKE_CURRENT_BINARY_DIR}/campaign_leo
      DEPENDS msd-mc msd-mc-merge VERBATIM)
  endif()
endif()
