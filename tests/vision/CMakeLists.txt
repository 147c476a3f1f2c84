beamguide_test(vision_test
  SOURCES detectors_test.cc cog_window_test.cc crlb_test.cc electrode_detector_test.cc accuracy_stats_test.cc realdata_test.cc adaptive_test.cc
  LINK beamguide_vision yaml-cpp)

# detector plugins: shared libraries loaded by detector_plugin_test (and the CLI tests)
foreach(p good_plugin wrong_version_plugin builtin_name_plugin not_a_plugin)
  add_library(test_${p} MODULE plugins/${p}.cc)
  target_link_libraries(test_${p} PRIVATE beamguide_vision yaml-cpp beamguide_warnings)
  set_target_properties(test_${p} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plugins
                        CXX_VISIBILITY_PRESET hidden)
endforeach()
beamguide_test(detector_plugin_test SOURCES detector_plugin_test.cc LINK beamguide_vision yaml-cpp)
target_compile_definitions(detector_plugin_test PRIVATE
  TEST_GOOD_PLUGIN="$<TARGET_FILE:test_good_plugin>"
  TEST_WRONG_VERSION_PLUGIN="$<TARGET_FILE:test_wrong_version_plugin>"
  TEST_BUILTIN_NAME_PLUGIN="$<TARGET_FILE:test_builtin_name_plugin>"
  TEST_NOT_A_PLUGIN="$<TARGET_FILE:test_not_a_plugin>")
add_dependencies(detector_plugin_test test_good_plugin test_wrong_version_plugin test_builtin_name_plugin
                 test_not_a_plugin)
