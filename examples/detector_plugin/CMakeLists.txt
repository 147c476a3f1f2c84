# A spot detector built outside beamguide as a run-time plugin, against the
# installed package (docs/detector_plugins.md):
#   cmake -S examples/detector_plugin -B /tmp/wcentroid -DCMAKE_PREFIX_PATH=<beamguide prefix>
#   cmake --build /tmp/wcentroid
#   beamguide bench --detector-plugin /tmp/wcentroid/libwcentroid.so --detectors wcentroid,cog ...
cmake_minimum_required(VERSION 3.18)
project(wcentroid_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# the plugin must be built against the very beamguide that loads it
find_package(beamguide 0.1 REQUIRED)
add_library(wcentroid MODULE wcentroid.cc)
# beamguide::vision brings the SpotDetector interface, OpenCV core and
# yaml-cpp; only the entry point need be visible
target_link_libraries(wcentroid PRIVATE beamguide::vision)
set_target_properties(wcentroid PROPERTIES CXX_VISIBILITY_PRESET hidden PREFIX "lib")
