# EVO: omnidirectional visual odometry (issue 4). Three groups of files so the
# parts can grow independently.

# Frame sources (EuRoC folders, image folders, live cameras) and outputs (PLY).
set(VO_IO_SOURCES dataset.cpp frame_source.cpp point_cloud.cpp)
set(VO_IO_TESTS dataset_test.cpp frame_source_test.cpp point_cloud_test.cpp)

# EKF fusion of the VO motion with the IMU.
set(VO_EKF_SOURCES imu_integration.cpp imu_preintegration.cpp vi_initialisation.cpp ekf.cpp)
set(VO_EKF_TESTS imu_integration_test.cpp imu_preintegration_test.cpp vi_initialisation_test.cpp
    ekf_test.cpp)

# Front end, initialisation, motion and depth, depth filter, pipeline.
set(VO_CORE_SOURCES stage_timer.cpp reprojection_cost.cpp motion_depth.cpp
    feature_detector.cpp feature_tracker.cpp depth_filter.cpp two_view_init.cpp
    frame_gate.cpp track_set.cpp initialiser.cpp body_motion.cpp odometry.cpp
    ekf_feeder.cpp run_collector.cpp run.cpp imu_factor.cpp window_options.cpp
    marginalisation.cpp first_estimate_cost.cpp bearing_factor.cpp keyframe_window.cpp window_feeder.cpp)
set(VO_CORE_TESTS stage_timer_test.cpp motion_depth_test.cpp frontend_test.cpp two_view_depth_test.cpp odometry_test.cpp
    odometry_robustness_test.cpp run_test.cpp rotation_warp_test.cpp imu_factor_test.cpp
    marginalisation_test.cpp keyframe_window_test.cpp keyframe_window_scale_test.cpp
    keyframe_window_marginalisation_test.cpp window_feeder_test.cpp
    test_flights.cpp)

aploop_module(vo
  SOURCES ${VO_IO_SOURCES} ${VO_EKF_SOURCES} ${VO_CORE_SOURCES}
  TESTS ${VO_IO_TESTS} ${VO_EKF_TESTS} ${VO_CORE_TESTS}
  # The end-to-end tests on the rendered flights and the whole-dataset render
  # are slow (vo_test_properties.cmake); the video test skips without an MJPG
  # writer. Each gets a ctest entry of its own.
  ALONE "^(Odometry|OdometryRobustness|RunVo|RunVoWindow)\\.|^EurocDataset\\.RenderedShortDatasetReadsBack$|^VideoCapture\\.VideoFileFramesAreGreyWithIncreasingStamps$"
  # eval is public: vo/run.hpp returns eval::Trajectory.
  DEPS aploop::core aploop::camera aploop::epf aploop::eval Eigen3::Eigen OpenCV::core
       OpenCV::videoio
  PRIVATE_DEPS OpenCV::imgproc OpenCV::imgcodecs OpenCV::features2d OpenCV::video Ceres::ceres
               opengv nlohmann_json::nlohmann_json yaml-cpp
  TEST_DEPS aploop::sim Ceres::ceres OpenCV::imgproc OpenCV::imgcodecs)

# The rendered test flights (test_flights.hpp): rendered once per ctest run by
# the fixture vo.render_test_flights into the build tree; the end-to-end tests
# require it and carry the label `slow` (vo_test_properties.cmake, applied to
# the discovered tests), so `ctest -LE slow` is the quick loop.
if(APLOOP_BUILD_TESTS)
  set(VO_TEST_DATA ${PROJECT_BINARY_DIR}/test-data/vo)
  add_executable(aploop_vo_testdata test_flights_main.cpp test_flights.cpp)
  set_target_properties(aploop_vo_testdata PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                      ${PROJECT_BINARY_DIR}/tests)
  target_link_libraries(aploop_vo_testdata PRIVATE aploop_vo aploop::sim aploop::eval
                                                   aploop_warnings)
  foreach(target aploop_vo_testdata aploop_vo_tests)
    target_compile_definitions(${target} PRIVATE APLOOP_VO_TEST_DATA="${VO_TEST_DATA}")
  endforeach()
  add_test(NAME vo.render_test_flights COMMAND aploop_vo_testdata)
  set_tests_properties(vo.render_test_flights PROPERTIES FIXTURES_SETUP vo_flights
                                                         LABELS "vo;slow")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
               ${CMAKE_CURRENT_SOURCE_DIR}/vo_test_properties.cmake)
endif()
