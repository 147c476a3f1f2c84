# libFuzzer targets, one per reader of outside data (docs/reliability.md).
# Needs clang and BEAMGUIDE_SANITIZE (the project's code is built with
# coverage instrumentation, whose callbacks the ASan runtime provides).
# Each target is a ctest labelled `fuzz` that runs it for
# BEAMGUIDE_FUZZ_SECONDS over its seeds (fuzz.seeds makes them first).
set(BEAMGUIDE_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz ctest runs its target")
set(_seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds)

add_library(beamguide_fuzz_support STATIC fuzz_support.cc)
target_include_directories(beamguide_fuzz_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(beamguide_fuzz_support PUBLIC beamguide_common PRIVATE beamguide_warnings)

# beamguide_fuzzer(NAME SOURCE SEEDS dir DICT file LINK libs... [DEFINES defs...])
function(beamguide_fuzzer name source)
  cmake_parse_arguments(F "" "SEEDS;DICT" "LINK;DEFINES" ${ARGN})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE beamguide_fuzz_support ${F_LINK} beamguide_warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE
    BEAMGUIDE_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/sim/loop/scenarios" ${F_DEFINES})
  add_test(NAME fuzz.${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:${name}> ${_seeds}/${F_SEEDS}
                   ${CMAKE_CURRENT_SOURCE_DIR}/dicts/${F_DICT} ${CMAKE_CURRENT_BINARY_DIR}/runs/${name}
                   ${BEAMGUIDE_FUZZ_SECONDS})
  math(EXPR _timeout "${BEAMGUIDE_FUZZ_SECONDS} * 3 + 120")
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz FIXTURES_REQUIRED fuzz_seeds TIMEOUT ${_timeout})
endfunction()

add_test(NAME fuzz.seeds
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_seeds.sh $<TARGET_FILE:beamguide> ${PROJECT_SOURCE_DIR} ${_seeds})
set_tests_properties(fuzz.seeds PROPERTIES LABELS fuzz FIXTURES_SETUP fuzz_seeds TIMEOUT 300)

beamguide_fuzzer(fuzz_scenario scenario_fuzzer.cc SEEDS scenario DICT scenario.dict LINK beamguide_sim_loop)
beamguide_fuzzer(fuzz_campaign campaign_fuzzer.cc SEEDS campaign DICT campaign.dict LINK beamguide_sim_campaign)
beamguide_fuzzer(fuzz_manifest manifest_fuzzer.cc SEEDS manifest DICT dataset.dict LINK beamguide_data)
beamguide_fuzzer(fuzz_frames_csv dataset_fuzzer.cc SEEDS frames_csv DICT dataset.dict LINK beamguide_data
  DEFINES BEAMGUIDE_FUZZ_FILE="frames.csv" BEAMGUIDE_FUZZ_TEMPLATE="${_seeds}/template_raw")
beamguide_fuzzer(fuzz_raw_frames dataset_fuzzer.cc SEEDS raw_frames DICT raw.dict LINK beamguide_data
  DEFINES BEAMGUIDE_FUZZ_FILE="frames.raw" BEAMGUIDE_FUZZ_TEMPLATE="${_seeds}/template_raw")
beamguide_fuzzer(fuzz_image image_fuzzer.cc SEEDS image DICT image.dict LINK beamguide_data)
beamguide_fuzzer(fuzz_detector_config detector_config_fuzzer.cc SEEDS detector_config DICT detector.dict
  LINK beamguide_vision)
beamguide_fuzzer(fuzz_detections detections_fuzzer.cc SEEDS detections DICT detections.dict LINK beamguide_data)
