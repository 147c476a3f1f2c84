beamguide_module(beamguide_common
  SOURCES atomic_file.cc config_reader.cc
  LINK yaml-cpp)
target_compile_definitions(beamguide_common PUBLIC BEAMGUIDE_VERSION="${PROJECT_VERSION}")
