beamguide_module(beamguide_control control
  SOURCES kinematics.cc trig_table.cc damped_inverse.cc joint_limits.cc endpoint_follower.cc
          joint_feedback.cc theta1_estimator.cc supervisor.cc controller.cc
          announcement.cc beam_predictor.cc search_pattern.cc recovery.cc measurement_gate.cc
          sincos_table.cc resonance_estimator.cc ar2_fit.cc self_test.cc preview_shaper.cc
  PUBLIC beamguide_common Eigen3::Eigen)
# the control tick is a chain of small functions in separate files (gates, Eq. 1,
# limits, filters, tables): link-time optimisation inlines across them
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_property(TARGET beamguide_control PROPERTY INTERPROCEDURAL_OPTIMIZATION TRUE)
  target_link_options(beamguide_control PRIVATE -flto-partition=one)  # a small library: one job
endif()
