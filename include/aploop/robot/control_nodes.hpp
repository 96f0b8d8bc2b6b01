#pragma once
// The FlyPi's control chain as graph nodes: the simulated vehicle's physics
// and pose fixes, the estimator, the cascaded controller and the mixer.
// Stamps: the estimate carries the stamp of the newest pose fix fused (the
// camera exposure it stands for), the controller and mixer pass it on, so
// the motor node's latency is exposure -> motor command.

#include <array>
#include <limits>
#include <memory>
#include <optional>

#include "aploop/robot/battery.hpp"
#include "aploop/robot/device_nodes.hpp"
#include "aploop/robot/evo_ekf.hpp"
#include "aploop/robot/flight_supervisor.hpp"
#include "aploop/robot/imu_loss_observer.hpp"
#include "aploop/robot/land_detector.hpp"
#include "aploop/robot/pose_imu_filter.hpp"
#include "aploop/robot/quad_controller.hpp"
#include "aploop/robot/quad_mixer.hpp"
#include "aploop/robot/sim_vehicle.hpp"
#include "aploop/sim/flight_trajectory.hpp"

namespace aploop::robot {

/// Steps the simulated vehicle to the graph clock; publishes its true pose
/// on `truth` (for the run's trajectory files; nothing downstream of the
/// controller may read it).
class VehicleNode final : public Node {
 public:
  VehicleNode(std::string name, NodeOptions options, std::shared_ptr<SimVehicle> vehicle);
  [[nodiscard]] std::string kind() const override { return "sim_vehicle"; }
  void step(StepContext& ctx) override;
  Output<Pose>& truth = add_output<Pose>("truth");

 private:
  std::shared_ptr<SimVehicle> vehicle_;
  std::size_t steps_ = 0;
};

/// Pose fixes from the simulated vehicle (the stand-in for EVO + EKF); they
/// stop after `dropout_s` of the run (a lost EVO, for the safe reaction).
class PoseFixNode final : public Node {
 public:
  PoseFixNode(std::string name, NodeOptions options, std::shared_ptr<SimVehicle> vehicle,
              double dropout_s = std::numeric_limits<double>::infinity());
  [[nodiscard]] std::string kind() const override { return "pose_fix"; }
  void step(StepContext& ctx) override;
  Output<Pose>& out = add_output<Pose>("pose");

 private:
  std::shared_ptr<SimVehicle> vehicle_;
  double dropout_s_, start_ = -1.0;
};

/// PoseImuFilter: IMU samples on `imu` (every one), pose fixes on `pose`;
/// publishes the state on `state` after each IMU batch, and the estimated
/// pose on `estimate` (for the trajectory files).
class EstimatorNode final : public Node {
 public:
  /// No IMU sample for `imu_timeout_s`: the IMU is lost, and the fixes go
  /// out as vision-only states (EstimatedState::imu_lost).
  EstimatorNode(std::string name, NodeOptions options, PoseImuFilterOptions filter,
                double imu_timeout_s = 0.1);
  [[nodiscard]] std::string kind() const override { return "pose_imu_filter"; }
  void step(StepContext& ctx) override;
  Input<ImuReading>& imu = add_input<ImuReading>("imu");
  Input<Pose>& pose = add_input<Pose>("pose");
  Output<EstimatedState>& state = add_output<EstimatedState>("state");
  Output<Pose>& estimate = add_output<Pose>("estimate");

 private:
  PoseImuFilter filter_;
  double imu_timeout_s_, last_imu_ = -1.0;
  double fix_stamp_ = 0.0;
  bool has_fix_ = false;
};

/// EvoEkf (evo_ekf.hpp): IMU samples on `imu` (every one), EVO's results on
/// `evo`; once started, publishes the state on `state` after each IMU batch,
/// stamped with the exposure time of the newest fresh EVO frame (so the
/// supervisor lands when EVO stops and the motor node's latency is exposure
/// -> motor command), and the estimated pose on `estimate`. A motion the
/// EKF refuses for another reason than its gate is a handled fault (logged
/// once per kind; the EKF goes on with the IMU and the next motions). No IMU
/// sample for `imu_timeout_s`: the IMU is lost, and EVO's motions go out
/// chained (EvoEkf::chain_vision) as vision-only states.
class EvoEkfNode final : public Node {
 public:
  EvoEkfNode(std::string name, NodeOptions options, EvoEkfOptions filter,
             const Eigen::Vector3d& start_position, double start_yaw, double imu_timeout_s = 0.1);
  ~EvoEkfNode() override;  ///< Logs what the filter fused.
  [[nodiscard]] std::string kind() const override { return "evo_ekf"; }
  void step(StepContext& ctx) override;
  Input<ImuReading>& imu = add_input<ImuReading>("imu");
  Input<EvoMeasurement>& evo = add_input<EvoMeasurement>("evo");
  /// The controller's touch-down (its `landed` output, a feedback edge):
  /// from then on the robot stands with its motors off, and the estimate is
  /// held where it was at zero velocity (the IMU's time still advancing it,
  /// so the controller does not see an IMU loss); EVO's results are not
  /// fused, so the floor's stop of a skid, felt by the IMU but barely seen
  /// by EVO, cannot gate them into a "divergence".
  Input<double>& landed = add_input<double>("landed");
  Output<EstimatedState>& state = add_output<EstimatedState>("state");
  Output<Pose>& estimate = add_output<Pose>("estimate");
  [[nodiscard]] const EvoEkf& filter() const { return filter_; }
  [[nodiscard]] bool told_landed() const { return landed_; }
  [[nodiscard]] long after_landing() const { return after_landing_; }

 private:
  EvoEkf filter_;
  double imu_timeout_s_, last_imu_ = -1.0;
  std::string last_problem_;
  bool diverged_reported_ = false, landed_ = false;
  EstimatedState held_;     ///< The estimate at the touch-down (zero velocity).
  long after_landing_ = 0;  ///< EVO results after the touch-down (not fused).
};

/// The cascaded controller at its rate, following `path` (the mission; in
/// simulation the world's designed flight) from the node's first step on.
/// Before the first estimate it outputs nothing (the motors keep their state).
/// The FlightSupervisor lands when the estimate's pose fixes get old (the
/// state's stamp is its newest fix); that is reported as a handled fault.
///
/// IMU loss: when the estimate stops advancing (its time older than
/// `imu_timeout_s` for that long of the controller's own steps: the IMU node
/// stopped publishing, not the process stalling) or the estimator sends
/// vision-only poses (EstimatedState::imu_lost), the controller flies on its
/// ImuLossObserver from then on: started at the last estimate made with the
/// IMU, brought to the present by replaying the commands sent since, then
/// driven by its own commands and corrected by the vision poses. The
/// supervisor hovers and lands on it; reported as a handled fault.
///
/// The mission's own landing (LandDetector on the path, when it ends on the
/// ground): once down, the motors stop (zero output from then on) and the
/// landing's mission time goes out once on `landed` (for the estimator);
/// logged, not a fault.
class ControllerNode final : public Node {
 public:
  ControllerNode(std::string name, NodeOptions options, QuadControllerOptions controller,
                 std::shared_ptr<const sim::FlightTrajectory> path,
                 FlightSupervisorOptions supervisor = {}, double imu_timeout_s = 0.1,
                 LandDetectorOptions land = {});
  [[nodiscard]] std::string kind() const override { return "quad_controller"; }
  void step(StepContext& ctx) override;
  Input<EstimatedState>& in = add_input<EstimatedState>("state");
  Output<ControlOutput>& out = add_output<ControlOutput>("wrench");
  /// The path setpoint it flies to, at a quarter of its rate (the intended
  /// path of the run, on the controller's own time base).
  Output<Pose>& setpoint = add_output<Pose>("setpoint");
  /// Once, at the mission's touch-down: its mission time [s].
  Output<double>& landed = add_output<double>("landed");
  [[nodiscard]] bool imu_lost() const { return imu_lost_; }
  [[nodiscard]] const LandDetector& land_detector() const { return land_; }
  [[nodiscard]] const ImuLossObserver& observer() const { return observer_; }

 private:
  void start_observer(double now);
  QuadController controller_;
  FlightSupervisor supervisor_;
  LandDetector land_;
  ImuLossObserver observer_;
  double imu_timeout_s_, vision_timeout_s_;
  bool landing_reported_ = false, halt_reported_ = false, imu_lost_ = false;
  std::shared_ptr<const sim::FlightTrajectory> path_;
  std::optional<Stamped<EstimatedState>> latest_;  ///< Newest estimate made with the IMU.
  std::optional<Stamped<EstimatedState>> vision_;  ///< Newest vision-only pose (IMU lost).
  bool vision_pending_ = false;
  /// The commands sent, newest last (a ring allocated once: nothing is
  /// allocated in the rate loop), for the observer's start.
  struct Sent {
    double t;
    ControlOutput c;
  };
  std::array<Sent, 128> sent_{};
  std::size_t sent_head_ = 0, sent_size_ = 0;
  double start_ = -1.0, last_ = -1.0;
  /// The newest estimate's time, or the end of this thread's last stall.
  double fresh_at_ = -std::numeric_limits<double>::infinity();
  std::size_t steps_ = 0;
};

/// Thrust and torques to ESC throttles, compensating the battery voltage
/// given on `battery` (the full pack voltage until a reading arrives).
class MixerNode final : public Node {
 public:
  MixerNode(std::string name, NodeOptions options, QuadMixerOptions mixer);
  [[nodiscard]] std::string kind() const override { return "quad_mixer"; }
  void step(StepContext& ctx) override;
  Input<ControlOutput>& in = add_input<ControlOutput>("wrench");
  Input<BatteryReading>& battery = add_input<BatteryReading>("battery");
  Output<Throttle>& out = add_output<Throttle>("throttle");

 private:
  QuadMixer mixer_;
  double voltage_;
};

}  // namespace aploop::robot
