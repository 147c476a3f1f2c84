find_package(GTest REQUIRED)
include(GoogleTest)

# beamguide_test(NAME SOURCES... LINK libs...): one gtest executable, each
# TEST registered with ctest.
function(beamguide_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LINK" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  # tests may call OpenCV themselves (test frames, image files)
  target_link_libraries(${name} PRIVATE ${T_LINK} ${OpenCV_LIBS} GTest::gtest GTest::gtest_main beamguide_warnings)
  target_compile_definitions(${name} PRIVATE
    BEAMGUIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    BEAMGUIDE_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/data/samples"
    BEAMGUIDE_CLI="$<TARGET_FILE:beamguide>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
endfunction()

# tests/<module>/ mirrors the sources (DESIGN.md section 8).
foreach(m ${BEAMGUIDE_MODULES} apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})
  endif()
endforeach()

# the installed package from outside: cmake --install, examples/consumer, the installed Python module
add_test(NAME install.consumer
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${BEAMGUIDE_PYTHON})
set_tests_properties(install.consumer PROPERTIES TIMEOUT 600)
# detector plugins: the test plugins through the tool, then the example built against the installed package
add_test(NAME plugin.cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/detector_plugin_cli_test.sh $<TARGET_FILE:beamguide>
                 $<TARGET_FILE_DIR:test_good_plugin> ${PROJECT_SOURCE_DIR})
add_test(NAME install.detector_plugin
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/detector_plugin_install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${BEAMGUIDE_PYTHON})
set_tests_properties(install.detector_plugin PROPERTIES TIMEOUT 600)
add_test(NAME self_contained.no_paths_outside COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/self_contained_test.sh ${PROJECT_SOURCE_DIR})
# a real one-node Slurm started by tests/slurm_fixture.sh: needs root and the
# Slurm and munge packages, skips otherwise; `ctest -LE slurm` leaves it out
add_test(NAME slurm.backend COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_backend_test.sh $<TARGET_FILE:beamguide>
                                    ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm.backend PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE)
# Ctrl-C / SIGTERM during `run`: exit 128 + signal, the run folder and recording keep what ran
add_test(NAME run.interrupted_keeps_what_ran
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_interrupt_test.sh $<TARGET_FILE:beamguide> ${PROJECT_SOURCE_DIR})
set_tests_properties(run.interrupted_keeps_what_ran PROPERTIES TIMEOUT 300)
add_test(NAME layering.libraries_do_not_plot COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/libraries_do_not_plot_test.sh ${PROJECT_SOURCE_DIR})

# a detector written outside the project, scored on the frozen benchmark (README "Benchmark your own detector")
if(BEAMGUIDE_PYTHON)
  add_test(NAME score.outside_detector
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/outside_detector_test.sh $<TARGET_FILE:beamguide> ${BEAMGUIDE_PYTHON}
                   ${PROJECT_SOURCE_DIR})
endif()
