# The Python package msd (python/): a CPython extension over the library's static archive,
# laid out with the package's Python files in <build>/python/msd, and its C helpers (the
# bit-for-bit driver of the tests, the C side of the benchmark) in <build>/python.
# Configure with -DMSD_BUILD_PYTHON=ON (README, "Python"). Debian's python3 (/usr/bin/python3,
# the one python3-numpy is built for) is used unless -DPython3_EXECUTABLE says otherwise.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module NumPy)

set(MSD_PY_OUT ${CMAKE_BINARY_DIR}/python)
Python3_add_library(msd_python MODULE WITH_SOABI src/_msd.c)
target_link_libraries(msd_python PRIVATE msd_static Python3::NumPy)
target_compile_options(msd_python PRIVATE -Wall -Wextra ${MSD_FP_FLAGS})
set_target_properties(msd_python PROPERTIES OUTPUT_NAME _msd
  LIBRARY_OUTPUT_DIRECTORY ${MSD_PY_OUT}/msd C_VISIBILITY_PRESET hidden)

# the package's Python files, copied next to the extension
file(GLOB MSD_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/msd/*.py)
set(MSD_PY_COPIED "")
foreach(f ${MSD_PY_SOURCES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${MSD_PY_OUT}/msd/${name}
    COMMAND ${CMAKE_COMMAND} -E copy ${f} ${MSD_PY_OUT}/msd/${name}
    DEPENDS ${f} VERBATIM)
  list(APPEND MSD_PY_COPIED ${MSD_PY_OUT}/msd/${name})
endforeach()
add_custom_target(msd_python_files ALL DEPENDS ${MSD_PY_COPIED})
add_dependencies(msd_python msd_python_files)

# C helpers of the tests and the benchmark
add_executable(msd_py_bits tests/bits_driver.c)
add_executable(msd_py_bench_c bench/bench_c.c)
foreach(t msd_py_bits msd_py_bench_c)
  target_link_libraries(${t} PRIVATE msd_static)
  target_compile_options(${t} PRIVATE ${MSD_WARNINGS} ${MSD_FP_FLAGS})
  set_target_properties(${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${MSD_PY_OUT})
endforeach()
add_dependencies(msd_python msd_py_bits msd_py_bench_c)
# the tests read msd-mc's files (test_api.py, read_campaign): build it with the package
if(TARGET msd-mc)
  add_dependencies(msd_python msd-mc)
endif()

if(MSD_BUILD_TESTS)
  add_test(NAME python_pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_pytest PROPERTIES
    ENVIRONMENT "MSD_PYTHON_DIR=${MSD_PY_OUT};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
endif()

# cmake --install: the package into <prefix>/${MSD_PYTHON_INSTALL_DIR}
set(MSD_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
  "Where cmake --install puts the msd package, relative to the prefix")
# (component "python": cmake --install build --component python installs the package alone)
install(TARGETS msd_python LIBRARY DESTINATION ${MSD_PYTHON_INSTALL_DIR}/msd COMPONENT python)
install(FILES ${MSD_PY_SOURCES} DESTINATION ${MSD_PYTHON_INSTALL_DIR}/msd COMPONENT python)
