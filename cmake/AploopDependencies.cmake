# All third-party packages come from Debian 12 (scripts/install-deps).
# cmake/aploopConfig.cmake.in finds the same packages for an installed aploop:
# keep the two lists in step.
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# OpenCV components are linked per module (OpenCV::<component>, below).
# photo and ximgproc are used only by benchmark programs, which are skipped
# when they are absent (bench/epf.cmake).
set(APLOOP_OPENCV_COMPONENTS core imgproc imgcodecs videoio video features2d)
set(APLOOP_OPENCV_OPTIONAL_COMPONENTS photo ximgproc)
find_package(OpenCV 4.6 REQUIRED COMPONENTS ${APLOOP_OPENCV_COMPONENTS}
             OPTIONAL_COMPONENTS ${APLOOP_OPENCV_OPTIONAL_COMPONENTS})
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy)
# EVO: Ceres (sliding-window motion and depth) and OpenGV (RANSAC relative pose).
find_package(Ceres 2.1 REQUIRED)
find_package(opengv REQUIRED)
# geometry: PCL 1.13 (clouds, segmentation, normals) and FCL (exact distances
# and collisions for ground truth). PCL's headers are heavy: include them only
# in src/geometry/pcl_*.cpp, never in a public header.
if(geometry IN_LIST APLOOP_MODULES)
  find_package(PCL 1.13 REQUIRED COMPONENTS common io search kdtree sample_consensus
               segmentation features filters)
endif()
find_package(fcl 0.7 REQUIRED)
# exec: MuJoCo 2.2 (physics, headless). robot: libgpiod (C++ bindings) and
# i2c-dev (a kernel header; libi2c for the SMBus helpers). fleet: Cyclone DDS.
if(exec IN_LIST APLOOP_MODULES)
  find_package(mujoco 2.2 REQUIRED)
endif()
pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiodcxx)
find_library(APLOOP_I2C_LIBRARY NAMES i2c REQUIRED)
# fleet's MCAP files: CRC32 from zlib, zstd-compressed chunks (what Foxglove
# and rosbag2 read).
if(fleet IN_LIST APLOOP_MODULES)
  find_package(CycloneDDS REQUIRED)
  find_package(ZLIB REQUIRED)
  pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
endif()
if(APLOOP_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(APLOOP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# OpenCV's imported targets are called opencv_<component>, without a
# namespace, so a misspelt name would silently become a "-lopencv_..." flag.
# The aliases OpenCV::<component> make CMake refuse unknown names; exported
# targets still name opencv_<component>, which the package config finds.
foreach(component IN LISTS APLOOP_OPENCV_COMPONENTS APLOOP_OPENCV_OPTIONAL_COMPONENTS)
  if(TARGET opencv_${component})
    add_library(OpenCV::${component} ALIAS opencv_${component})
  endif()
endforeach()
set(APLOOP_OPENCV_MISSING "")
foreach(component IN LISTS APLOOP_OPENCV_OPTIONAL_COMPONENTS)
  if(NOT TARGET opencv_${component})
    list(APPEND APLOOP_OPENCV_MISSING ${component})
  endif()
endforeach()
if(APLOOP_OPENCV_MISSING)
  message(STATUS "OpenCV optional components not found: ${APLOOP_OPENCV_MISSING}")
endif()
