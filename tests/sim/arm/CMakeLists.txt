beamguide_test(sim_arm_test SOURCES arm_plant_test.cc arm_model_test.cc drive_test.cc LINK beamguide_sim_arm)
