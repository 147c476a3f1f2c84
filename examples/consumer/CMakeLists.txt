# A project outside beamguide that uses its installed CMake package:
#   cmake -S examples/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=<beamguide prefix>
cmake_minimum_required(VERSION 3.18)
project(beamguide_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(beamguide 0.1 REQUIRED)
add_executable(consumer main.cc)
# vision (a detector on a cv::Mat) and control (one Eq. (1) follower step):
# neither brings ViSP or Bullet onto this project's compile or link line.
target_link_libraries(consumer PRIVATE beamguide::vision beamguide::control)
