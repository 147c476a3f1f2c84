beamguide_module(beamguide_vision
  SOURCES camera_model.cc spot_measurement.cc
  LINK beamguide_common ${OpenCV_LIBS} visp_core visp_blob Eigen3::Eigen)
