beamguide_module(beamguide_sim_loop
  SOURCES scenario.cc sensor_chain.cc closed_loop.cc metrics.cc run_metrics.cc run_folder.cc paper.cc identify.cc
  LINK beamguide_common beamguide_control beamguide_guidance beamguide_vision beamguide_sim_arm
       beamguide_sim_optics nlohmann_json::nlohmann_json yaml-cpp Eigen3::Eigen)
target_compile_definitions(beamguide_sim_loop PRIVATE
  BEAMGUIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BEAMGUIDE_PYTHON="${BEAMGUIDE_PYTHON}")
