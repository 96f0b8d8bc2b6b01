aploop_module(core
  SOURCES error.cpp validate.cpp text.cpp file_io.cpp output.cpp csv.cpp progress.cpp stats.cpp
          parallel.cpp lie.cpp log.cpp image_io.cpp quiet_stderr.cpp data_dir.cpp direction_set.cpp
  TESTS csv_test.cpp output_test.cpp validate_test.cpp text_test.cpp stats_test.cpp lie_test.cpp
        image_io_test.cpp error_test.cpp log_test.cpp data_dir_test.cpp direction_set_test.cpp
  # Skips when APLOOP_DATA_DIR is set: a skip needs an entry of its own.
  ALONE "^DataDir\\.ThisTestFindsTheSourceData$"
  DEPS Eigen3::Eigen OpenCV::core
  PRIVATE_DEPS OpenCV::imgcodecs spdlog::spdlog Threads::Threads
  TEST_DEPS OpenCV::imgcodecs)
# The source tree's data/, the last place data_dir() looks (a build tree); set
# on the one file that uses it.
set_property(SOURCE data_dir.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             APLOOP_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
