beamguide_test(data_test
  SOURCES dataset_test.cc frame_source_test.cc
  LINK beamguide_data beamguide_common beamguide_vision)
