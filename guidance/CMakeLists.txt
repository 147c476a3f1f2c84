beamguide_module(beamguide_guidance
  SOURCES path_program.cc beam_manipulator.cc
  LINK beamguide_common Eigen3::Eigen)
