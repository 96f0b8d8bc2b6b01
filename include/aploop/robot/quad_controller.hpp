#pragma once
// The cascaded quadrotor controller (the FlyPi's "PID controller" node):
// position -> velocity -> attitude -> body rate, the structure of PX4's
// multicopter controllers.
// - Position: P on the position error gives a velocity (limited), plus the
//   path's velocity as feed-forward; a PID per axis on the velocity gives
//   the acceleration, plus the path's acceleration.
// - Thrust vector m (a + g e_z), tilt-limited; its direction and the
//   commanded yaw give the desired attitude (Mellinger & Kumar, ICRA 2011,
//   eq. 6-8); the collective thrust is its projection on the present body z.
// - Attitude: P on the quaternion error gives the body rate (limited).
// - Rate: a PID per axis gives the angular acceleration; torque = J a + w x J w.
// The controller sees the estimate only (EstimatedState), never the truth.

#include <Eigen/Geometry>
#include <string>
#include <string_view>

#include "aploop/robot/pid.hpp"

namespace aploop::robot {

struct EstimatedState {
  double t = 0.0;
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_body = Eigen::Vector3d::Zero();  ///< Body rate (bias-corrected gyro).
  /// The IMU is lost: this is only a vision pose at t (p_world and
  /// q_world_body; v_world and w_body are not known), for the controller's
  /// IMU-loss observer (ImuLossObserver), never to be flown on directly.
  bool imu_lost = false;
};

struct PathSetpoint {
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();  ///< Feed-forward.
  Eigen::Vector3d a_world = Eigen::Vector3d::Zero();  ///< Feed-forward.
  double yaw = 0.0;
};

struct QuadControllerOptions {
  double mass = 0.6;                                ///< Airframe mass [kg].
  Eigen::Vector3d inertia{3.5e-3, 3.5e-3, 6.0e-3};  ///< Principal moments [kg m^2].
  double position_gain = 1.5;                       ///< [1/s]
  double max_velocity = 2.0;                        ///< [m/s]
  /// Velocity PID per axis: acceleration [m/s^2] from the velocity error.
  PidOptions velocity{3.0, 1.0, 0.0, -6.0, 6.0, 0.0};
  double max_tilt = 0.6;       ///< [rad] (~35 deg)
  double attitude_gain = 7.0;  ///< [1/s]
  double max_rate = 5.0;       ///< [rad/s]
  /// Rate PID for roll and pitch, and for yaw: angular acceleration [rad/s^2].
  PidOptions rate_roll_pitch{14.0, 4.0, 0.15, -300.0, 300.0, 0.005};
  PidOptions rate_yaw{6.0, 1.0, 0.0, -50.0, 50.0, 0.0};
  [[nodiscard]] std::string validate(std::string_view owner = "controller") const;
};

struct ControlOutput {
  double thrust = 0.0;                               ///< Collective [N].
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  ///< Body [N m].
  Eigen::Vector3d rate_setpoint = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude_setpoint = Eigen::Quaterniond::Identity();
};

class QuadController {
 public:
  explicit QuadController(QuadControllerOptions options);
  /// The full cascade, one step of dt.
  ControlOutput update(const PathSetpoint& path, const EstimatedState& estimate, double dt);
  /// Level flight at a vertical speed (no position loop): the attitude is
  /// held level at `yaw`, the thrust follows the vertical velocity PID. For
  /// landing without position fixes, where holding a dead-reckoned position
  /// would chase the IMU's drift.
  ControlOutput update_level(double vz_setpoint, double yaw, const EstimatedState& estimate,
                             double dt);
  /// The inner loops only: attitude setpoint and collective thrust given.
  ControlOutput update_attitude(const Eigen::Quaterniond& q_setpoint, double thrust,
                                double yaw_rate_ff, const EstimatedState& estimate, double dt);
  /// The rate loop only.
  Eigen::Vector3d update_rate(const Eigen::Vector3d& rate_setpoint, const Eigen::Vector3d& rate,
                              double dt);
  void reset();
  [[nodiscard]] const QuadControllerOptions& options() const { return options_; }

 private:
  QuadControllerOptions options_;
  Pid vx_, vy_, vz_, rx_, ry_, rz_;
};

}  // namespace aploop::robot
