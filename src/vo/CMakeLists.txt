# EVO: omnidirectional visual odometry (issue 4). Three groups of files so the
# parts can grow independently.

# Frame sources (EuRoC folders, image folders, live cameras) and outputs (PLY).
set(VO_IO_SOURCES)
set(VO_IO_TESTS)

# EKF fusion of the VO motion with the IMU.
set(VO_EKF_SOURCES imu_integration.cpp ekf.cpp)
set(VO_EKF_TESTS imu_integration_test.cpp ekf_test.cpp)

# Front end, initialisation, motion and depth, depth filter, pipeline.
set(VO_CORE_SOURCES stage_timer.cpp)
set(VO_CORE_TESTS stage_timer_test.cpp)

aploop_module(vo
  SOURCES ${VO_IO_SOURCES} ${VO_EKF_SOURCES} ${VO_CORE_SOURCES}
  TESTS ${VO_IO_TESTS} ${VO_EKF_TESTS} ${VO_CORE_TESTS}
  DEPS aploop::core aploop::camera aploop::epf Eigen3::Eigen aploop::opencv Threads::Threads
  PRIVATE_DEPS Ceres::ceres opengv nlohmann_json::nlohmann_json
  TEST_DEPS aploop::sim aploop::eval)
