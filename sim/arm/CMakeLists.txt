# Bullet stays private: no public header includes it.
beamguide_module(beamguide_sim_arm sim_arm
  SOURCES planar_chain.cc arm_model.cc drive.cc arm_multibody.cc arm_params.cc arm_plant.cc arm_inspect.cc
  PUBLIC beamguide_common beamguide_control Eigen3::Eigen
  PRIVATE PkgConfig::BULLET)
# ViSP adds -fopenmp globally; keep Eigen single-threaded here (small matrices,
# and no thread pool inside the physics step).
target_compile_definitions(beamguide_sim_arm PRIVATE EIGEN_DONT_PARALLELIZE)
