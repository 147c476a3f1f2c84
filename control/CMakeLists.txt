beamguide_module(beamguide_control control
  SOURCES kinematics.cc trig_table.cc damped_inverse.cc joint_limits.cc endpoint_follower.cc
          joint_feedback.cc theta1_estimator.cc supervisor.cc controller.cc
          announcement.cc beam_predictor.cc search_pattern.cc recovery.cc measurement_gate.cc
          sincos_table.cc
  PUBLIC beamguide_common Eigen3::Eigen)
