beamguide_module(beamguide_sim_campaign sim_campaign
  SOURCES campaign_spec.cc run_list.cc stats.cc run_record.cc campaign_runner.cc campaign_outputs.cc
          campaign_report.cc slurm_script.cc
  PUBLIC beamguide_common beamguide_sim_loop nlohmann_json::nlohmann_json yaml-cpp)
