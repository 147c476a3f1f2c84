beamguide_test(control_test
  SOURCES kinematics_test.cc
  LINK beamguide_control)
