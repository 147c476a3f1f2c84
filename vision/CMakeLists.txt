# Public headers need OpenCV's core only; ViSP and the other OpenCV modules
# stay inside the library.
beamguide_module(beamguide_vision vision
  SOURCES camera_model.cc spot_measurement.cc detector_common.cc spot_detector.cc
          cog_detectors.cc window_recentring.cc fit_detectors.cc gauss_mle.cc vpdot2_detector.cc
          electrode_detector.cc crlb.cc accuracy_stats.cc
          beam_moments.cc acquisition.cc adaptive_detector.cc iso11146_detector.cc
          detector_registry.cc plugin_loader.cc
  PUBLIC beamguide_common opencv_core Eigen3::Eigen yaml-cpp
  PRIVATE ${OpenCV_LIBS} visp_core visp_blob ${CMAKE_DL_LIBS})
