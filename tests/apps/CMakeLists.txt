# command-level tests of the tool's own outputs (videos, HTML reports); they
# run the beamguide executable (BEAMGUIDE_CLI) and its Python scripts
beamguide_test(apps_cli_test
  SOURCES animate_test.cc
  LINK beamguide_common nlohmann_json::nlohmann_json)
add_dependencies(apps_cli_test beamguide)
