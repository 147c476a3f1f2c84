beamguide_module(beamguide_sim_arm
  SOURCES planar_chain.cc arm_plant.cc arm_inspect.cc
  LINK beamguide_common beamguide_control PkgConfig::BULLET Eigen3::Eigen)
# ViSP adds -fopenmp globally; keep Eigen single-threaded here (small matrices,
# and no thread pool inside the physics step).
target_compile_definitions(beamguide_sim_arm PRIVATE EIGEN_DONT_PARALLELIZE)
