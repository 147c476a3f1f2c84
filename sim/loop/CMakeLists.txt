beamguide_module(beamguide_sim_loop sim_loop
  SOURCES scenario.cc sensor_chain.cc closed_loop.cc timeseries.cc metrics.cc run_metrics.cc run_folder.cc paper.cc
          paper_runs.cc paper_table.cc paper_facts.cc paper_prediction.cc paper_report.cc identify.cc
          announcements.cc fault_injector.cc
  PUBLIC beamguide_common beamguide_control beamguide_guidance beamguide_vision beamguide_sim_arm
         beamguide_sim_optics nlohmann_json::nlohmann_json yaml-cpp Eigen3::Eigen)
