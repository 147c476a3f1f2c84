beamguide_test(sim_optics_test
  SOURCES beam_hit_test.cc camera_renderer_test.cc electrode_renderers_test.cc render_cli_test.cc
  LINK beamguide_sim_optics)
