// Robot files: a good simulated robot builds into devices and a graph; a bad
// file reports every problem at once, each with file, line and key (unknown
// keys, unknown types, unknown devices and calibrations, port type
// mismatches); hardware that is absent is a device status, not a file problem.

#include <gtest/gtest.h>

#include "aploop/robot/robot.hpp"
#include "test_support.hpp"

namespace aploop::robot {
namespace {

using testing::error_of;

const SimWorld& world() {
  static const SimWorld w("indoor", sim::Preset::kShort);
  return w;
}

BuildOptions sim_options() {
  return {.clock = std::make_shared<SimClock>(), .world = &world(), .node_types = {}, .faults = {}};
}

constexpr const char* kGood = R"(format: aploop-robot 1
name: testbot
devices:
  imu: {type: sim_imu, rate_hz: 200, noise: false}
  motors: {type: sim_motors, count: 4}
nodes:
  imu_reader: {type: imu, device: imu, rate_hz: 200, deadline_s: 0.004}
  motor_out: {type: motors, device: motors}
connections: []
)";

TEST(RobotDescription, BuildsDevicesAndNodes) {
  auto robot = Robot::build(kGood, "good.yaml", sim_options());
  EXPECT_EQ(robot->description().name, "testbot");
  ASSERT_EQ(robot->devices().all().size(), 2u);
  EXPECT_TRUE(robot->devices().all_ok());
  EXPECT_EQ(robot->devices().find("imu")->description, "simulated IMU at 200 Hz in indoor");
  EXPECT_EQ(robot->graph().size(), 2u);
  EXPECT_EQ(robot->graph().find("imu_reader")->options().rate_hz, 200.0);
}

TEST(RobotDescription, ReportsEveryProblemWithFileLineAndKey) {
  const std::string bad = R"(format: aploop-robot 1
name: bad
colour: red
devices:
  imu: {type: sim_imu, rate: 200}
  cam: {type: sim_camera, camera: nosuchcam}
  lidar: {type: velodyne}
nodes:
  imu_reader: {type: imu, device: imu, rate_hz: 200}
  rec: {type: trajectory, deadline_s: -1}
  log: {type: trajectory}
  cam_reader: {type: camera, device: gps}
  pilot: {type: autopilot}
connections:
  - {from: imu_reader.imu, to: log.pose, policy: fifo, capacity: 8}
  - {from: imu_reader.imu, to: rec.pose, policy: lifo}
  - {from: ghost.out, to: rec.pose}
)";
  const std::string e = error_of([&] { Robot::build(bad, "bad.yaml", sim_options()); });
  for (const char* expected : {
           "bad.yaml:3: colour: unknown key",
           "bad.yaml:5: devices.imu.rate: unknown key",
           "bad.yaml:6: devices.cam.camera: unknown camera 'nosuchcam'",
           "bad.yaml:7: devices.lidar.type: unknown device type 'velodyne' (known: encoder, esc,",
           "bad.yaml:10: nodes.rec: nodes.rec.deadline_s = -1: must be >= 0",
           "bad.yaml:12: nodes.cam_reader.device: unknown device 'gps'",
           "bad.yaml:13: nodes.pilot.type: unknown node type 'autopilot'",
           "bad.yaml:15: connections: edge imu_reader.imu -> log.pose: port type mismatch: output "
           "carries aploop::robot::ImuReading, input expects Eigen::Transform<double, 3, 1, 0>",
           "bad.yaml:16: connections[1].policy: 'lifo': must be latest or fifo",
           "bad.yaml:17: connections: ghost.out -> rec.pose: unknown node 'ghost'",
       })
    EXPECT_NE(e.find(expected), std::string::npos) << expected << "\nin: " << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);  // one line
  EXPECT_EQ(e.rfind("10 problems: ", 0), 0u) << e;
}

TEST(RobotDescription, RefusesAWrongFormatAndMissingCalibration) {
  const std::string e = error_of([] {
    Robot::build(R"(format: aploop-robot 9
name: x
devices:
  cam: {type: image_folder, folder: imgs, calibration: cam}
)",
                 "x.yaml", sim_options());
  });
  EXPECT_NE(e.find("x.yaml:1: format: must be 'aploop-robot 1', not 'aploop-robot 9'"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("x.yaml:4: devices.cam.calibration: 'cam' is not in calibrations"),
            std::string::npos)
      << e;
  EXPECT_NE(
      error_of([] { Robot::build("[1, 2", "y.yaml", sim_options()); }).find("y.yaml:1: not YAML"),
      std::string::npos);
}

TEST(RobotDescription, AbsentHardwareIsADeviceStatusNotAFileProblem) {
  const std::string text = R"(format: aploop-robot 1
name: hw
devices:
  imu: {type: mpu6050, bus: /nonexistent/i2c-7, address: 0x68}
nodes:
  imu_reader: {type: imu, device: imu, rate_hz: 200}
)";
  auto robot = Robot::build(
      text, "hw.yaml",
      {.clock = std::make_shared<SteadyClock>(), .world = nullptr, .node_types = {}, .faults = {}});
  const DeviceHandle* imu = robot->devices().find("imu");
  ASSERT_NE(imu, nullptr);
  EXPECT_FALSE(imu->ok);
  EXPECT_NE(imu->error.find("/nonexistent/i2c-7: cannot open the I2C adapter"), std::string::npos)
      << imu->error;
  EXPECT_FALSE(robot->devices().all_ok());
  // And a simulated device without a world says what is missing.
  auto sim = Robot::build(
      kGood, "good.yaml",
      {.clock = std::make_shared<SimClock>(), .world = nullptr, .node_types = {}, .faults = {}});
  EXPECT_EQ(sim->devices().find("imu")->error, "a simulated device: run with --sim WORLD");
}

}  // namespace
}  // namespace aploop::robot

namespace aploop::robot {
namespace {

// The shipped robot files: the hardware ones parse cleanly; the simulated
// ones build completely (every device answers, every connection is typed).
TEST(RobotFiles, ShippedFilesAreValid) {
  const std::filesystem::path dir = std::filesystem::path(APLOOP_SOURCE_DIR) / "robots";
  for (const char* name : {"flypi.yaml", "wheelpi.yaml"}) {
    const RobotDescription d = read_robot_description(dir / name);
    EXPECT_FALSE(d.nodes.empty()) << name;
    EXPECT_NE(description_dot(d).find("digraph"), std::string::npos);
  }
  // wheelpi-sim.yaml also publishes ROS 2 topics (the fleet's node types):
  // the fleet tests build it (RobotFileNodes.ShippedSimRobotsBuild).
  EXPECT_FALSE(read_robot_description(dir / "wheelpi-sim.yaml").nodes.empty());
  const SimWorld office("office", sim::Preset::kShort);
  for (const char* name : {"flypi-sim.yaml", "flypi-sim-posefix.yaml"}) {
    auto robot = Robot::load(dir / name, {.clock = std::make_shared<SteadyClock>(),
                                          .world = &office,
                                          .node_types = {},
                                          .faults = {}});
    EXPECT_TRUE(robot->devices().all_ok()) << name;
    EXPECT_EQ(robot->graph().size(), robot->description().nodes.size()) << name;
  }
}

}  // namespace
}  // namespace aploop::robot
