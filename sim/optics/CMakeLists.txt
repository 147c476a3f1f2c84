beamguide_module(beamguide_sim_optics
  SOURCES beam_hit.cc fast_gauss.cc camera_renderer.cc electrode_renderers.cc
  LINK beamguide_common beamguide_vision beamguide_guidance ${OpenCV_LIBS} Eigen3::Eigen)
