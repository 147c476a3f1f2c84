beamguide_module(beamguide_control
  SOURCES kinematics.cc
  LINK beamguide_common Eigen3::Eigen)
