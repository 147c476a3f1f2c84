cmake_minimum_required(VERSION 3.18)
project(beamguide VERSION 0.1.0 LANGUAGES CXX)

# Options --------------------------------------------------------------------
option(BEAMGUIDE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BEAMGUIDE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang, with BEAMGUIDE_SANITIZE)" OFF)
if(DEFINED ENV{CI})
  set(_werror_default ON)
else()
  set(_werror_default OFF)
endif()
option(BEAMGUIDE_WERROR "Treat warnings in beamguide's own code as errors" ${_werror_default})
# Tests, benchmarks and the build type are the top-level project's business:
# under add_subdirectory / FetchContent they default off and nothing is forced.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(_beamguide_top_level ON)
else()
  set(_beamguide_top_level OFF)
endif()
option(BEAMGUIDE_BUILD_TESTS "Build the gtest suite" ${_beamguide_top_level})
option(BEAMGUIDE_BUILD_BENCH "Build the Google Benchmark programs" ${_beamguide_top_level})
option(BEAMGUIDE_BUILD_PYTHON "Build the Python module (pybind11)" ON)

if(_beamguide_top_level AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
include(GNUInstallDirs)
if(BEAMGUIDE_BUILD_TESTS OR BEAMGUIDE_FUZZ)
  enable_testing()  # before any folder adds a test (python/ does)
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
find_package(ZLIB REQUIRED)  # the raw frame container's per-frame CRC-32
find_package(PkgConfig REQUIRED)
# Bullet's CMake files carry relative paths; the double-precision build is
# found through pkg-config and defines BT_USE_DOUBLE_PRECISION.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(PNG REQUIRED)  # data/png_file.cc: PNG frames with libpng's messages kept
pkg_check_modules(AVUTIL REQUIRED IMPORTED_TARGET libavutil)  # FFmpeg's messages in our errors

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
  # No recovery: the first UBSan report ends the program, so a test fails on it.
  # No vptr check: it compares type identities across libraries, and at exit
  # libproj (which OpenCV loads) releases its own shared_ptr through our
  # instrumented copy of the inline release function, a report in no code of
  # ours that no suppression can silence without recovery.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all)
  # No function multiversioning (target_clones): its ifunc resolvers run while
  # the dynamic loader relocates, before the sanitizers' run-time is up, and
  # the instrumented resolvers crash there.
  add_compile_definitions(BEAMGUIDE_NO_TARGET_CLONES)
endif()
if(BEAMGUIDE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT BEAMGUIDE_SANITIZE)
    message(FATAL_ERROR "BEAMGUIDE_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++) and -DBEAMGUIDE_SANITIZE=ON")
  endif()
  # coverage feedback from all of our code; the fuzz targets link libFuzzer itself
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Libraries are shared: what a library links PRIVATE (ViSP, Bullet, most of
# OpenCV) then stays out of its users' link line, and the Python module and
# run-time plugins load the same code the tool runs. Every library lands in
# <build>/lib, beside <build>/share/beamguide, as in the install tree, so the
# code finds its scripts and scenarios the same way in both (common/share_dir.h).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# Headers are spelled <beamguide/MODULE/file.h> in the sources and the install
# tree alike. The source folders stay at the top level; the build tree gets
# include/beamguide/MODULE as a symbolic link to each folder, so the same
# spelling resolves there and no generic "common/" reaches a user's path.
set(BEAMGUIDE_BUILD_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${BEAMGUIDE_BUILD_INCLUDE_DIR}/beamguide)
foreach(top common control guidance vision sim data)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${top} ${BEAMGUIDE_BUILD_INCLUDE_DIR}/beamguide/${top} SYMBOLIC)
endforeach()

# What the tool and the libraries read at run time: <prefix>/share/beamguide
# installed, the same layout of links in the build tree.
set(BEAMGUIDE_BUILD_SHARE_DIR ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/beamguide)
file(MAKE_DIRECTORY ${BEAMGUIDE_BUILD_SHARE_DIR})
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/scripts ${BEAMGUIDE_BUILD_SHARE_DIR}/scripts SYMBOLIC)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/sim/loop/scenarios ${BEAMGUIDE_BUILD_SHARE_DIR}/scenarios SYMBOLIC)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/sim/campaign/examples ${BEAMGUIDE_BUILD_SHARE_DIR}/campaigns SYMBOLIC)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/sim/arm/presets ${BEAMGUIDE_BUILD_SHARE_DIR}/arm_presets SYMBOLIC)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/sim/optics/examples ${BEAMGUIDE_BUILD_SHARE_DIR}/optics SYMBOLIC)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/data/samples ${BEAMGUIDE_BUILD_SHARE_DIR}/samples SYMBOLIC)

# beamguide_module(NAME EXPORT_NAME SOURCES... [PUBLIC libs...] [PRIVATE libs...]):
# one library per folder, exported as beamguide::EXPORT_NAME. PUBLIC is only
# what the folder's headers include.
set(BEAMGUIDE_EXPORTED_TARGETS "" CACHE INTERNAL "")
function(beamguide_module name export_name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(${name} SHARED ${M_SOURCES})
  add_library(beamguide::${export_name} ALIAS ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${export_name}
                        VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${BEAMGUIDE_BUILD_INCLUDE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${name} PUBLIC ${M_PUBLIC} PRIVATE ${M_PRIVATE} beamguide_warnings)
  # gcc lets no call to an exported function inside a shared library be inlined
  # (another library could interpose it); we never interpose ours, and the control
  # tick is made of such small calls (sin/cos table, gates, limits)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${name} PRIVATE -fno-semantic-interposition)
    # and the linker then binds those calls inside the library directly, not through the PLT
    target_link_options(${name} PRIVATE -Wl,-Bsymbolic-functions)
  endif()
  set(BEAMGUIDE_EXPORTED_TARGETS ${BEAMGUIDE_EXPORTED_TARGETS} ${name} CACHE INTERNAL "")
endfunction()

# Modules: each folder owns its CMakeLists.txt (DESIGN.md section 2).
# BEAMGUIDE_SKIP_MODULES (developers only) leaves folders out of a build tree.
set(BEAMGUIDE_SKIP_MODULES "" CACHE STRING "Module folders to leave out (developer builds)")
set(BEAMGUIDE_MODULES common control guidance vision sim/arm sim/optics sim/loop sim/campaign data)
list(REMOVE_ITEM BEAMGUIDE_MODULES ${BEAMGUIDE_SKIP_MODULES})
foreach(m ${BEAMGUIDE_MODULES})
  if(EXISTS ${PROJECT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})
  endif()
endforeach()

add_subdirectory(apps)
if(BEAMGUIDE_BUILD_PYTHON)
  add_subdirectory(python)
endif()
include(cmake/install.cmake)

if(BEAMGUIDE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(BEAMGUIDE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(BEAMGUIDE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
