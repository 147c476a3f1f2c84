beamguide_test(sim_campaign_test
  SOURCES campaign_spec_test.cc run_list_test.cc stats_test.cc campaign_runner_test.cc slurm_test.cc
  LINK beamguide_sim_campaign)
target_compile_definitions(sim_campaign_test PRIVATE
  BEAMGUIDE_SCENARIOS="${PROJECT_SOURCE_DIR}/sim/loop/scenarios"
  BEAMGUIDE_CAMPAIGNS="${PROJECT_SOURCE_DIR}/sim/campaign/examples")
