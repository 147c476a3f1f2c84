# Install rules and the CMake package: find_package(beamguide) gives the
# namespaced targets beamguide::common, ::control, ::guidance, ::vision,
# ::sim_arm, ::sim_optics, ::sim_loop, ::sim_campaign, ::data and ::sim (the three
# simulation parts arm, optics and loop).
include(CMakePackageConfigHelpers)

add_library(beamguide_sim INTERFACE)
add_library(beamguide::sim ALIAS beamguide_sim)
set_target_properties(beamguide_sim PROPERTIES EXPORT_NAME sim)
target_link_libraries(beamguide_sim INTERFACE beamguide_sim_arm beamguide_sim_optics beamguide_sim_loop)

install(TARGETS ${BEAMGUIDE_EXPORTED_TARGETS} beamguide_sim EXPORT beamguideTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS beamguide RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# public headers keep their folder below include/beamguide/
foreach(top common control guidance vision sim data)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${top}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/beamguide/${top}
          FILES_MATCHING PATTERN "*.h")
endforeach()

# what the tool reads at run time (common/share_dir.h)
set(_share ${CMAKE_INSTALL_DATADIR}/beamguide)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scripts/ DESTINATION ${_share}/scripts USE_SOURCE_PERMISSIONS
        PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sim/loop/scenarios/ DESTINATION ${_share}/scenarios)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sim/campaign/examples/ DESTINATION ${_share}/campaigns)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sim/arm/presets/ DESTINATION ${_share}/arm_presets)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sim/optics/examples/ DESTINATION ${_share}/optics)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/samples/ DESTINATION ${_share}/samples)
install(FILES ${PROJECT_SOURCE_DIR}/data/FORMAT.md ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/beamguide)
install(EXPORT beamguideTargets NAMESPACE beamguide:: DESTINATION ${_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/beamguideConfig.cmake.in
  ${PROJECT_BINARY_DIR}/beamguideConfig.cmake INSTALL_DESTINATION ${_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/beamguideConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/beamguideConfig.cmake ${PROJECT_BINARY_DIR}/beamguideConfigVersion.cmake
        DESTINATION ${_cmake_dir})
