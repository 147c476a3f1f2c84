beamguide_test(control_test
  SOURCES kinematics_test.cc trig_table_test.cc endpoint_follower_test.cc supervisor_test.cc
          joint_feedback_test.cc biquad_test.cc encoder_test.cc damped_inverse_test.cc joint_limits_test.cc
          beam_predictor_test.cc search_pattern_test.cc sincos_table_test.cc theta1_estimator_test.cc ring_buffer_test.cc resonance_estimator_test.cc self_test_test.cc preview_shaper_test.cc
  LINK beamguide_control)
