beamguide_module(beamguide_guidance guidance
  SOURCES path_program.cc beam_manipulator.cc
  PUBLIC beamguide_common Eigen3::Eigen yaml-cpp)
