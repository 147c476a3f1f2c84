beamguide_test(sim_loop_test
  SOURCES paper_experiments_test.cc scenario_test.cc identify_test.cc sensor_chain_test.cc metrics_test.cc
          run_metrics_test.cc envelope_test.cc reacquisition_test.cc announcements_test.cc interrupt_test.cc faults_test.cc
  LINK beamguide_sim_loop)
target_compile_definitions(sim_loop_test PRIVATE
  BEAMGUIDE_SCENARIOS="${PROJECT_SOURCE_DIR}/sim/loop/scenarios")
