# EVO: omnidirectional visual odometry (issue 4). Three groups of files so the
# parts can grow independently.

# Frame sources (EuRoC folders, image folders, live cameras) and outputs (PLY).
set(VO_IO_SOURCES dataset.cpp frame_source.cpp point_cloud.cpp)
set(VO_IO_TESTS dataset_test.cpp frame_source_test.cpp point_cloud_test.cpp)

# EKF fusion of the VO motion with the IMU.
set(VO_EKF_SOURCES imu_integration.cpp ekf.cpp)
set(VO_EKF_TESTS imu_integration_test.cpp ekf_test.cpp)

# Front end, initialisation, motion and depth, depth filter, pipeline.
set(VO_CORE_SOURCES stage_timer.cpp reprojection_cost.cpp motion_depth.cpp
    feature_detector.cpp feature_tracker.cpp depth_filter.cpp two_view_init.cpp odometry.cpp run.cpp)
set(VO_CORE_TESTS stage_timer_test.cpp motion_depth_test.cpp frontend_test.cpp two_view_depth_test.cpp odometry_test.cpp
    odometry_robustness_test.cpp run_test.cpp)

aploop_module(vo
  SOURCES ${VO_IO_SOURCES} ${VO_EKF_SOURCES} ${VO_CORE_SOURCES}
  TESTS ${VO_IO_TESTS} ${VO_EKF_TESTS} ${VO_CORE_TESTS}
  DEPS aploop::core aploop::camera aploop::epf Eigen3::Eigen aploop::opencv Threads::Threads
  PRIVATE_DEPS Ceres::ceres opengv nlohmann_json::nlohmann_json yaml-cpp
  TEST_DEPS aploop::sim aploop::eval)
