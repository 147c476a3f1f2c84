# command-level tests of the tool's own outputs (videos, HTML reports); they
# run the beamguide executable (BEAMGUIDE_CLI) and its Python scripts
beamguide_test(apps_cli_test
  SOURCES animate_test.cc
  LINK beamguide_common nlohmann_json::nlohmann_json)
add_dependencies(apps_cli_test beamguide)

# report.html in a real headless browser (Debian's chromium; skips without it)
if(BEAMGUIDE_PYTHON)
  add_test(NAME report.html_in_a_browser
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/html_report_test.sh $<TARGET_FILE:beamguide> ${BEAMGUIDE_PYTHON}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(report.html_in_a_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
