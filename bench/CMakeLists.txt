find_package(benchmark REQUIRED)

# Every bench/*_bench.cc is one Google Benchmark program linked to all modules.
file(GLOB BEAMGUIDE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(src ${BEAMGUIDE_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE BEAMGUIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE benchmark::benchmark benchmark::benchmark_main ${OpenCV_LIBS} beamguide_warnings)
  foreach(lib beamguide_common beamguide_control beamguide_guidance beamguide_vision
              beamguide_sim_arm beamguide_sim_optics beamguide_sim_loop beamguide_data)
    if(TARGET ${lib})
      target_link_libraries(${name} PRIVATE ${lib})
    endif()
  endforeach()
endforeach()
