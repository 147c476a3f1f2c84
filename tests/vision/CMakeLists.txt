beamguide_test(vision_test
  SOURCES detectors_test.cc cog_window_test.cc crlb_test.cc electrode_detector_test.cc accuracy_stats_test.cc realdata_test.cc adaptive_test.cc
  LINK beamguide_vision yaml-cpp)
