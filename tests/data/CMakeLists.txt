beamguide_test(data_test
  SOURCES dataset_test.cc frame_source_test.cc detections_file_test.cc png_file_test.cc
  LINK beamguide_data beamguide_common beamguide_vision PNG::PNG)

# command-level tests: they run the beamguide executable (BEAMGUIDE_CLI)
beamguide_test(data_cli_test
  SOURCES cli_test.cc score_cli_test.cc
  LINK beamguide_data beamguide_common beamguide_vision beamguide_sim_optics nlohmann_json::nlohmann_json)
add_dependencies(data_cli_test beamguide)
