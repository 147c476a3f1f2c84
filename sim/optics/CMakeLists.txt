beamguide_module(beamguide_sim_optics sim_optics
  SOURCES beam_hit.cc fast_gauss.cc background_noise.cc camera_renderer.cc electrode_renderers.cc
  PUBLIC beamguide_common beamguide_vision beamguide_guidance opencv_core Eigen3::Eigen
  PRIVATE ${OpenCV_LIBS})
