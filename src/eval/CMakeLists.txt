aploop_module(eval
  SOURCES trajectory.cpp association.cpp alignment.cpp metrics.cpp report.cpp
  TESTS trajectory_test.cpp alignment_test.cpp metrics_test.cpp report_test.cpp
  DEPS aploop::core Eigen3::Eigen aploop::opencv
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
