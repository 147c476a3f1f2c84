# The Python module `beamguide` (pybind11, numpy in and out): a package folder
# <build>/python/beamguide with __init__.py and the compiled _core, the same
# layout as installed (<prefix>/lib/python3/dist-packages/beamguide).
set(PYBIND11_FINDPYTHON ON)
if(BEAMGUIDE_PYTHON)
  set(Python_EXECUTABLE ${BEAMGUIDE_PYTHON})
endif()
find_package(pybind11 2.6 CONFIG)
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "beamguide: the Python module needs pybind11 (Debian: pybind11-dev python3-pybind11; "
                      "scripts/setup installs them) or -DBEAMGUIDE_BUILD_PYTHON=OFF")
endif()

set(BEAMGUIDE_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/beamguide)
pybind11_add_module(beamguide_python_core
  src/module.cc src/convert.cc src/python_detector.cc src/bind_vision.cc src/bind_sim.cc src/bind_data.cc
  src/bind_bench.cc)
set_target_properties(beamguide_python_core PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${BEAMGUIDE_PYTHON_PACKAGE_DIR}
  # installed: lib/python3/dist-packages/beamguide/_core.so -> lib/
  INSTALL_RPATH "$ORIGIN/../../..")
target_link_libraries(beamguide_python_core PRIVATE
  beamguide_common beamguide_vision beamguide_sim_optics beamguide_sim_loop beamguide_data beamguide_bench_kit
  beamguide_warnings)

# the pure-Python part of the package, copied beside _core at build time
add_custom_command(TARGET beamguide_python_core POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/beamguide/__init__.py
          ${BEAMGUIDE_PYTHON_PACKAGE_DIR}/__init__.py)

set(BEAMGUIDE_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/beamguide CACHE STRING
    "Where the Python package is installed, relative to the prefix")
install(TARGETS beamguide_python_core LIBRARY DESTINATION ${BEAMGUIDE_PYTHON_INSTALL_DIR})
install(FILES beamguide/__init__.py DESTINATION ${BEAMGUIDE_PYTHON_INSTALL_DIR})

# pytest (Debian's python3-pytest), driven by ctest
if(BEAMGUIDE_BUILD_TESTS)
  add_test(NAME python.pytest
           COMMAND ${BEAMGUIDE_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;BEAMGUIDE_CLI=$<TARGET_FILE:beamguide>;BEAMGUIDE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
