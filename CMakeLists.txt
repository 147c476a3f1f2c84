cmake_minimum_required(VERSION 3.18)
project(beamguide VERSION 0.1.0 LANGUAGES CXX)

# Options --------------------------------------------------------------------
option(BEAMGUIDE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(DEFINED ENV{CI})
  set(_werror_default ON)
else()
  set(_werror_default OFF)
endif()
option(BEAMGUIDE_WERROR "Treat warnings in beamguide's own code as errors" ${_werror_default})
option(BEAMGUIDE_BUILD_TESTS "Build the gtest suite" ON)
option(BEAMGUIDE_BUILD_BENCH "Build the Google Benchmark programs" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Dependencies (DESIGN.md section 6) -----------------------------------------
# ViSP's config appends -fopenmp -fPIC to the global flags and may reset the
# standard, so it is found first and the standard is fixed afterwards.
find_package(VISP 3.5 REQUIRED COMPONENTS visp_core visp_blob)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
# Bullet's CMake files carry relative paths; the double-precision build is
# found through pkg-config and defines BT_USE_DOUBLE_PRECISION.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Python with matplotlib for the plotting script (Debian's python3-matplotlib).
find_program(BEAMGUIDE_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT BEAMGUIDE_PYTHON)
  find_program(BEAMGUIDE_PYTHON NAMES python3)
endif()
if(BEAMGUIDE_PYTHON)
  execute_process(COMMAND ${BEAMGUIDE_PYTHON} -c "import matplotlib"
                  RESULT_VARIABLE _mpl_rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT _mpl_rc EQUAL 0)
    message(WARNING "${BEAMGUIDE_PYTHON} has no matplotlib: plots will be skipped")
  endif()
endif()

# Warnings and sanitizers for our own targets --------------------------------
add_library(beamguide_warnings INTERFACE)
target_compile_options(beamguide_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(BEAMGUIDE_WERROR)
  target_compile_options(beamguide_warnings INTERFACE -Werror)
endif()
if(BEAMGUIDE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# beamguide_module(NAME SOURCES... [LINK libs...]): one library per folder.
function(beamguide_module name)
  cmake_parse_arguments(M "" "" "SOURCES;LINK" ${ARGN})
  add_library(${name} STATIC ${M_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${M_LINK} PRIVATE beamguide_warnings)
endfunction()

# Modules: each folder owns its CMakeLists.txt (DESIGN.md section 2).
# BEAMGUIDE_SKIP_MODULES (developers only) leaves folders out of a build tree.
set(BEAMGUIDE_SKIP_MODULES "" CACHE STRING "Module folders to leave out (developer builds)")
set(BEAMGUIDE_MODULES common control guidance vision sim/arm sim/optics sim/loop data)
list(REMOVE_ITEM BEAMGUIDE_MODULES ${BEAMGUIDE_SKIP_MODULES})
foreach(m ${BEAMGUIDE_MODULES})
  if(EXISTS ${PROJECT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})
  endif()
endforeach()

add_subdirectory(apps)

if(BEAMGUIDE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BEAMGUIDE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
