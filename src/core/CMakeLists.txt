aploop_module(core
  SOURCES error.cpp validate.cpp text.cpp file_io.cpp output.cpp csv.cpp progress.cpp stats.cpp
          parallel.cpp lie.cpp log.cpp image_io.cpp quiet_stderr.cpp
  TESTS csv_test.cpp output_test.cpp validate_test.cpp text_test.cpp stats_test.cpp lie_test.cpp
        image_io_test.cpp error_test.cpp log_test.cpp
  DEPS Eigen3::Eigen aploop::opencv
  PRIVATE_DEPS spdlog::spdlog Threads::Threads)
