#pragma once
// Graph nodes around devices and estimators, the node types a robot file
// names: imu, camera, sonar, encoder, motors, evo, trajectory. Each has one
// job; ports are typed with the device's own reading type.

#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "aploop/eval/trajectory.hpp"
#include "aploop/robot/battery.hpp"
#include "aploop/robot/evo_frame.hpp"
#include "aploop/robot/evo_measurement.hpp"
#include "aploop/robot/imu.hpp"
#include "aploop/robot/motors.hpp"
#include "aploop/robot/node.hpp"
#include "aploop/robot/sonar.hpp"
#include "aploop/robot/wheel_encoder.hpp"
#include "aploop/vo/frame_source.hpp"

namespace aploop::camera {
struct MountedCamera;
}
namespace aploop::vo {
class Odometry;
}

namespace aploop::robot {

using Pose = Eigen::Isometry3d;  ///< T_world_body
using Throttle = std::vector<double>;

/// Polls an IMU at its rate and publishes every sample on `imu`. A sample
/// with a non-finite value, or no sample for `timeout_s`, is a handled fault
/// (reported once, naming the cause): the IMU is then lost for good and
/// nothing more is published, so the estimators stop propagating and the
/// controller's IMU-loss landing takes over (ControllerNode). A NaN never
/// reaches the EKF; an IMU that comes back is not trusted again (a human
/// decides that).
class ImuNode final : public Node {
 public:
  ImuNode(std::string name, NodeOptions options, std::shared_ptr<Imu> imu, double timeout_s);
  [[nodiscard]] std::string kind() const override { return "imu"; }
  void step(StepContext& ctx) override;
  Output<ImuReading>& out = add_output<ImuReading>("imu");
  [[nodiscard]] bool lost() const { return lost_; }

 private:
  std::shared_ptr<Imu> imu_;
  double timeout_s_;
  double last_sample_t_ = -1.0;
  bool lost_ = false;
};

/// Grabs a frame per step and publishes it on `image`, stamped with its
/// exposure time; after the end of the source it publishes nothing.
/// With `timeout_s` > 0, no frame for that long (a camera that stops, or a
/// stream that ended) is a handled fault, reported once: what reacts to it
/// is downstream (the supervisor lands on "no fresh pose").
class CameraNode final : public Node {
 public:
  CameraNode(std::string name, NodeOptions options, std::shared_ptr<vo::FrameSource> camera,
             double timeout_s = 0.0);
  [[nodiscard]] std::string kind() const override { return "camera"; }
  void step(StepContext& ctx) override;
  Output<vo::Frame>& out = add_output<vo::Frame>("image");

 private:
  std::shared_ptr<vo::FrameSource> camera_;
  double timeout_s_;
  double last_frame_t_ = -1.0;
  bool reported_ = false;
};

/// One range per step on `range` [m] (nothing published without an echo).
class SonarNode final : public Node {
 public:
  SonarNode(std::string name, NodeOptions options, std::shared_ptr<Sonar> sonar);
  [[nodiscard]] std::string kind() const override { return "sonar"; }
  void step(StepContext& ctx) override;
  Output<double>& out = add_output<double>("range");

 private:
  std::shared_ptr<Sonar> sonar_;
};

/// The encoder totals per step on `ticks`.
class EncoderNode final : public Node {
 public:
  EncoderNode(std::string name, NodeOptions options, std::shared_ptr<WheelEncoder> encoder);
  [[nodiscard]] std::string kind() const override { return "encoder"; }
  void step(StepContext& ctx) override;
  Output<EncoderReading>& out = add_output<EncoderReading>("ticks");

 private:
  std::shared_ptr<WheelEncoder> encoder_;
};

/// The battery reading per step on `battery`.
class BatteryNode final : public Node {
 public:
  BatteryNode(std::string name, NodeOptions options, std::shared_ptr<Battery> battery);
  [[nodiscard]] std::string kind() const override { return "battery"; }
  void step(StepContext& ctx) override;
  Output<BatteryReading>& out = add_output<BatteryReading>("battery");

 private:
  std::shared_ptr<Battery> battery_;
};

/// Sends `throttle` commands to the motors and records the latency from the
/// sensor stamp they carry: where the end-to-end latency is measured, once
/// per stamp (from the sensor sample to the first command computed from it;
/// the age of the newest sample at every command would also count the
/// camera's frame period).
class MotorNode final : public Node {
 public:
  MotorNode(std::string name, NodeOptions options, std::shared_ptr<Motors> motors);
  [[nodiscard]] std::string kind() const override { return "motors"; }
  void step(StepContext& ctx) override;
  Input<Throttle>& in = add_input<Throttle>("throttle");
  [[nodiscard]] Motors& motors() { return *motors_; }

 private:
  std::shared_ptr<Motors> motors_;
  double last_stamp_ = -std::numeric_limits<double>::infinity();
};

/// Collects the poses it receives on `pose` (a TUM file after the run).
class TrajectoryRecorder final : public Node {
 public:
  explicit TrajectoryRecorder(std::string name);
  [[nodiscard]] std::string kind() const override { return "trajectory"; }
  void step(StepContext& ctx) override;
  Input<Pose>& in = add_input<Pose>("pose");
  [[nodiscard]] eval::Trajectory trajectory() const;

 private:
  mutable std::mutex mutex_;
  eval::Trajectory trajectory_;
};

/// EVO, the omnidirectional visual odometry (vo::Odometry), on the frames of
/// `image`; publishes the body pose on `pose` when it has one (monocular: in
/// VO units), and for every frame it processed what the EKF fuses on
/// `motion` (stamped with the frame's exposure time).
class EvoNode final : public Node {
 public:
  EvoNode(std::string name, NodeOptions options, std::shared_ptr<camera::MountedCamera> camera);
  ~EvoNode() override;
  [[nodiscard]] std::string kind() const override { return "evo"; }
  void step(StepContext& ctx) override;
  Input<vo::Frame>& in = add_input<vo::Frame>("image");
  Output<Pose>& out = add_output<Pose>("pose");
  Output<EvoMeasurement>& motion = add_output<EvoMeasurement>("motion");

 private:
  std::shared_ptr<camera::MountedCamera> camera_;
  std::unique_ptr<vo::Odometry> odometry_;
  // Output "frame" (EvoFrame): filled only when something is connected.
  Output<EvoFrame>& frame_ = add_output<EvoFrame>("frame");
};

}  // namespace aploop::robot
