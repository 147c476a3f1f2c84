beamguide_module(beamguide_vision
  SOURCES camera_model.cc spot_measurement.cc detector_common.cc spot_detector.cc
          cog_detectors.cc window_recentring.cc fit_detectors.cc gauss_mle.cc vpdot2_detector.cc
          electrode_detector.cc crlb.cc accuracy_stats.cc
  LINK beamguide_common ${OpenCV_LIBS} visp_core visp_blob Eigen3::Eigen yaml-cpp)
