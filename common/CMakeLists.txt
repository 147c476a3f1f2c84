beamguide_module(beamguide_common common
  SOURCES atomic_file.cc config_reader.cc philox.cc revision.cc sha256.cc share_dir.cc task_pool.cc
  PUBLIC yaml-cpp
  PRIVATE ${CMAKE_DL_LIBS} Threads::Threads)
target_compile_definitions(beamguide_common PUBLIC BEAMGUIDE_VERSION="${PROJECT_VERSION}")
# the git revision, refreshed at every build (common/revision.cmake)
set(BEAMGUIDE_REVISION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/beamguide_revision.h)
add_custom_target(beamguide_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${BEAMGUIDE_REVISION_HEADER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/revision.cmake
  BYPRODUCTS ${BEAMGUIDE_REVISION_HEADER}
  COMMENT "beamguide: git revision")
add_dependencies(beamguide_common beamguide_revision)
target_include_directories(beamguide_common PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
