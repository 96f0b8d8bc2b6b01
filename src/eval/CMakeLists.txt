aploop_module(eval
  SOURCES trajectory.cpp association.cpp alignment.cpp metrics.cpp report.cpp
  TESTS trajectory_test.cpp alignment_test.cpp metrics_test.cpp report_test.cpp
  DEPS aploop::core Eigen3::Eigen OpenCV::core
  PRIVATE_DEPS OpenCV::imgproc OpenCV::imgcodecs nlohmann_json::nlohmann_json
  TEST_DEPS OpenCV::imgcodecs nlohmann_json::nlohmann_json)
