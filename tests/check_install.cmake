# Installs the library into a scratch prefix, then builds and runs consumers of each target
# two ways: with find_package(msd) (tests/install_consumer: msd::core, msd::analysis,
# msd::urdf, msd::msd, msd::msd_shared) and with pkg-config (msd-core, msd-analysis, msd-urdf,
# msd; static and shared); with TOOLS, the installed programs are there and msd-sim runs.
# Arguments: BUILD_DIR, SOURCE_DIR, WORK_DIR, CC, TOOLS.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed")
endif()
file(GLOB libdir ${WORK_DIR}/prefix/lib*)
# every library and package file is installed
foreach(f libmsd.a libmsd.so libmsd_core.a libmsd_analysis.a libmsd_urdf.a cmake/msd/msdConfig.cmake
          pkgconfig/msd.pc pkgconfig/msd-core.pc pkgconfig/msd-analysis.pc pkgconfig/msd-urdf.pc)
  if(NOT EXISTS ${libdir}/${f})
    message(FATAL_ERROR "not installed: ${libdir}/${f}")
  endif()
endforeach()

# ... and the programs of tools/ when they are built
if(TOOLS)
  foreach(f bin/msd-sim bin/msd-mc bin/msd-mc-merge share/msd/msd_mc/run_parallel.sh
            share/msd/msd_mc/campaign.sbatch)
    if(NOT EXISTS ${WORK_DIR}/prefix/${f})
      message(FATAL_ERROR "not installed: ${WORK_DIR}/prefix/${f}")
    endif()
  endforeach()
  execute_process(COMMAND ${WORK_DIR}/prefix/bin/msd-sim --help RESULT_VARIABLE rc OUTPUT_VARIABLE help)
  if(NOT rc EQUAL 0 OR NOT help MATCHES "^usage: msd-sim MODEL.urdf")
    message(FATAL_ERROR "the installed msd-sim does not run: ${rc} ${help}")
  endif()
endif()

# ---- find_package(msd) ----
set(consumer_src ${SOURCE_DIR}/tests/install_consumer)
execute_process(COMMAND ${CMAKE_COMMAND} -S ${consumer_src} -B ${WORK_DIR}/consumer
                        -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_C_COMPILER=${CC}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "find_package(msd) consumers: configure failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/consumer RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "find_package(msd) consumers: build failed")
endif()
file(STRINGS ${WORK_DIR}/consumer/consumers.txt names)
list(LENGTH names count)
if(count LESS 7)
  message(FATAL_ERROR "find_package(msd) consumers: ${count} programs listed, 7 expected")
endif()
foreach(name ${names})
  execute_process(COMMAND ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${libdir}
                          ${WORK_DIR}/consumer/${name} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "find_package(msd) consumer ${name}: run failed")
  endif()
endforeach()

# ---- pkg-config: each program with its part's package, and with msd ----
find_program(PKG_CONFIG pkg-config)
if(NOT PKG_CONFIG)
  message(STATUS "pkg-config not found: the pkg-config consumers are not checked")
  return()
endif()
set(ENV{PKG_CONFIG_PATH} "${libdir}/pkgconfig")
# name source package pkg-config options
set(pc_consumers
  pc_core         main.c     msd-core     --static
  pc_analysis     analysis.c msd-analysis --static
  pc_urdf         urdf.c     msd-urdf     --static
  pc_msd_static   urdf.c     msd          --static
  pc_msd_shared   main.c     msd          --shared
  pc_analysis_msd analysis.c msd          --shared)
while(pc_consumers)
  list(POP_FRONT pc_consumers name src pkg how)
  set(pc_args --cflags --libs ${pkg})
  if(how STREQUAL "--static")
    list(INSERT pc_args 0 --static)
  endif()
  execute_process(COMMAND ${PKG_CONFIG} ${pc_args} OUTPUT_VARIABLE flags
                  RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "pkg-config ${pkg} failed")
  endif()
  separate_arguments(flags UNIX_COMMAND "${flags}")
  set(link_mode "")
  if(how STREQUAL "--static" AND pkg STREQUAL "msd")
    # the union's archive, not its shared library: the linker takes the .so when both exist
    set(link_mode -Wl,-Bstatic -lmsd -Wl,-Bdynamic)
    list(REMOVE_ITEM flags -lmsd)
  endif()
  execute_process(COMMAND ${CC} -std=c11 ${consumer_src}/${src} ${flags} ${link_mode} -lm
                          -o ${WORK_DIR}/${name}
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "pkg-config consumer ${name} (${pkg} ${how}): build failed")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${libdir}
                          ${WORK_DIR}/${name} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "pkg-config consumer ${name} (${pkg} ${how}): run failed")
  endif()
endwhile()
message(STATUS "consumers of msd::core, analysis, urdf, msd, msd_shared and of msd-core.pc, "
               "msd-analysis.pc, msd-urdf.pc, msd.pc build and run")
