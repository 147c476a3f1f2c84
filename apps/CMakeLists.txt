# The beamguide command-line tool. Every apps/cmd_*.cc is one subcommand that
# registers itself (apps/command.h); they are compiled into the executable.
file(GLOB BEAMGUIDE_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cc)

# The synthetic sweep and the bench folder's files, shared by the tool and the
# Python module (beamguide.bench): not a library of the package, not installed.
add_library(beamguide_bench_kit STATIC sweep.cc bench_outputs.cc)
set_target_properties(beamguide_bench_kit PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(beamguide_bench_kit PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(beamguide_bench_kit PUBLIC beamguide_common beamguide_data beamguide_sim_optics
                      nlohmann_json::nlohmann_json PRIVATE beamguide_warnings)

add_executable(beamguide main.cc plots.cc plot_queue.cc animation.cc benchmark_preset.cc slurm_jobs.cc interrupt_signal.cc ${BEAMGUIDE_COMMAND_SOURCES})
# the interpreter that draws the plots (Debian's python3 with matplotlib)
target_compile_definitions(beamguide PRIVATE BEAMGUIDE_PYTHON="${BEAMGUIDE_PYTHON}")
target_include_directories(beamguide PRIVATE ${PROJECT_SOURCE_DIR})
# `info` prints the ViSP version from its header: the tool, not the libraries'
# users, needs ViSP's include path.
target_link_libraries(beamguide PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json visp_core ${OpenCV_LIBS}
                      beamguide_bench_kit beamguide_warnings)
foreach(lib beamguide_common beamguide_control beamguide_guidance beamguide_vision
            beamguide_sim_arm beamguide_sim_optics beamguide_sim_loop beamguide_sim_campaign beamguide_data)
  if(TARGET ${lib})
    target_link_libraries(beamguide PRIVATE ${lib})
  endif()
endforeach()
