# A user project that finds the installed library with find_package(msd): each program against
# the target that should be enough for it (the flight core, the analysis, URDF I/O) and against
# msd::msd, the union (static; msd::msd_shared for the shared library). The programs built are
# listed in consumers.txt for tests/check_install.cmake, which runs each.
cmake_minimum_required(VERSION 3.16)
project(msd_consumer C)
find_package(msd REQUIRED)
# name source target
set(consumers
  consumer          main.c     msd::msd
  consumer_shared   main.c     msd::msd_shared
  consumer_core     main.c     msd::core
  analysis          analysis.c msd::analysis
  analysis_msd      analysis.c msd::msd
  urdf              urdf.c     msd::urdf
  urdf_msd          urdf.c     msd::msd)
set(names "")
while(consumers)
  list(POP_FRONT consumers name src target)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ${target})
  list(APPEND names ${name})
endwhile()
string(REPLACE ";" "\n" names "${names}")
file(WRITE ${CMAKE_BINARY_DIR}/consumers.txt "${names}\n")
