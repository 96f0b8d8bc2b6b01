cmake_minimum_required(VERSION 3.25)
project(aploop VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(APLOOP_BUILD_TESTS "Build the unit tests" ON)
option(APLOOP_BUILD_BENCH "Build the benchmark and reproduction programs in bench/" ON)
option(APLOOP_FUZZ "Build libFuzzer targets (needs clang)" OFF)
# Unity builds compile each module's files in batches, so that Eigen, OpenCV
# and GoogleTest are parsed and instantiated once per batch instead of once
# per file: measured, the camera, sec and core libraries with their tests took
# 212 s of CPU file by file and 91 s in batches (docs/development.md, "CI").
# Switch it off (-DAPLOOP_UNITY_BUILD=OFF) for the fastest one-file rebuild.
option(APLOOP_UNITY_BUILD "Compile each target's sources in batches" ON)
set(APLOOP_SANITIZE "" CACHE STRING "Comma-separated sanitizers, e.g. address,undefined")

# Everything lands in predictable places: the CLI in build/bin, benchmarks in build/bench.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

# Modules, lowest first (docs: ../shared/design.md). A module folder that does
# not exist yet is simply skipped, so modules can land one at a time.
set(APLOOP_MODULES core epf camera sim eval vo sec geometry exec robot fleet)
# The arm64 build (cmake/toolchain-aarch64.cmake) leaves out the modules a Pi
# robot does not run, whose libraries (PCL, MuJoCo, Cyclone DDS) are not in
# its sysroot; their packages are then not looked for.
set(APLOOP_SKIP_MODULES "" CACHE STRING "Modules not to build, e.g. geometry;exec;fleet;sec")
list(REMOVE_ITEM APLOOP_MODULES ${APLOOP_SKIP_MODULES})

include(AploopDependencies)
include(AploopHelpers)

if(APLOOP_BUILD_TESTS)
  enable_testing()
endif()

foreach(module IN LISTS APLOOP_MODULES)
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${module}/CMakeLists.txt)
    add_subdirectory(src/${module})
    list(APPEND APLOOP_ENABLED_MODULES ${module})
  endif()
endforeach()
message(STATUS "aploop modules: ${APLOOP_ENABLED_MODULES}")

add_subdirectory(apps/aploop)
if(APLOOP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(APLOOP_FUZZ)
  add_subdirectory(fuzz)
endif()
include(AploopInstall)
if(APLOOP_BUILD_TESTS)
  add_subdirectory(tests)  # whole-project tests: the installed package
endif()
message(STATUS "aploop options: tests=${APLOOP_BUILD_TESTS} bench=${APLOOP_BUILD_BENCH} fuzz=${APLOOP_FUZZ} sanitize='${APLOOP_SANITIZE}'")
