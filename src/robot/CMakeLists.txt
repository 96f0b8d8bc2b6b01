# The robot runtime (issue 12): the node graph, devices behind interfaces
# with their Linux drivers and fakes, robot descriptions, controllers.

# Node graph runtime: clocks, typed ports, edge queues, executors.
set(ROBOT_GRAPH_SOURCES clock.cpp node.cpp graph.cpp)
set(ROBOT_GRAPH_TESTS graph_test.cpp clock_test.cpp)

# Devices: I2C bus (Linux i2c-dev and a fake), drivers with emulated chips.
set(ROBOT_DEVICE_SOURCES i2c_bus.cpp linux_i2c_bus.cpp fake_i2c.cpp mpu6050.cpp fake_mpu6050.cpp
    pca9685.cpp fake_pca9685.cpp esc_motors.cpp linux_gpio.cpp fake_gpio.cpp hc_sr04.cpp
    wheel_encoder.cpp battery.cpp ina219.cpp fake_ina219.cpp)
# Simulated devices (driven by sim).
set(ROBOT_SIM_SOURCES sim_imu.cpp sim_camera.cpp sim_world.cpp imu_fault.cpp camera_fault.cpp)
# Robot descriptions (YAML) and the nodes they name.
set(ROBOT_DESCRIPTION_SOURCES params.cpp description_yaml.cpp device_factory.cpp device_nodes.cpp
    robot_builder.cpp run_report.cpp description_dot.cpp epf_node.cpp fault_plan.cpp)
set(ROBOT_DESCRIPTION_TESTS description_test.cpp device_nodes_test.cpp epf_node_test.cpp
    fault_plan_test.cpp)
set(ROBOT_DEVICE_TESTS mpu6050_test.cpp pca9685_test.cpp gpio_devices_test.cpp sim_devices_test.cpp
    ina219_test.cpp)

# Control: PID, the cascaded quadrotor controller, the quad-X mixer.
set(ROBOT_CONTROL_SOURCES pid.cpp quad_mixer.cpp quad_controller.cpp pose_imu_filter.cpp evo_ekf.cpp sim_flight.cpp
    sim_vehicle.cpp control_nodes.cpp wheel_odometry.cpp waypoint_follower.cpp
    sim_ground_vehicle.cpp wheel_nodes.cpp flight_supervisor.cpp land_detector.cpp flight_metrics.cpp
    imu_loss_observer.cpp)
set(ROBOT_CONTROL_TESTS pid_test.cpp quad_control_test.cpp wheel_control_test.cpp evo_ekf_test.cpp
    fault_flight_test.cpp land_detector_test.cpp)

aploop_module(robot
  SOURCES ${ROBOT_GRAPH_SOURCES} ${ROBOT_DEVICE_SOURCES} ${ROBOT_SIM_SOURCES}
          ${ROBOT_DESCRIPTION_SOURCES} ${ROBOT_CONTROL_SOURCES}
  TESTS ${ROBOT_GRAPH_TESTS} ${ROBOT_DEVICE_TESTS} ${ROBOT_DESCRIPTION_TESTS}
        ${ROBOT_CONTROL_TESTS}
  # The flights on EVO are slow (robot_test_properties.cmake).
  ALONE "^SimFlight\\..*Evo"
  # sim and vo are public: the simulated devices take sim trajectories and
  # renderers, cameras are vo::FrameSource.
  # epf: the optional denoising node (epf_node.hpp names epf::Options).
  DEPS aploop::core aploop::epf aploop::sim aploop::vo Eigen3::Eigen Threads::Threads
  PRIVATE_DEPS PkgConfig::GPIOD yaml-cpp nlohmann_json::nlohmann_json)

if(APLOOP_BUILD_TESTS)
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
               ${CMAKE_CURRENT_SOURCE_DIR}/robot_test_properties.cmake)
endif()
