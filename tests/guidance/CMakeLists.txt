beamguide_test(guidance_test
  SOURCES path_program_test.cc beam_manipulator_test.cc
  LINK beamguide_guidance)
