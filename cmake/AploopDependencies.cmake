# All third-party packages come from Debian 12 (scripts/install-deps).
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs photo ximgproc videoio video features2d)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy)
# EVO: Ceres (sliding-window motion and depth) and OpenGV (RANSAC relative pose).
find_package(Ceres 2.1 REQUIRED)
find_package(opengv REQUIRED)
if(APLOOP_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(APLOOP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# OpenCV's own targets have no namespace; wrap the parts we use in one target.
add_library(aploop_opencv INTERFACE)
target_include_directories(aploop_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(aploop_opencv INTERFACE ${OpenCV_LIBS})
add_library(aploop::opencv ALIAS aploop_opencv)
