#pragma once
// Smooth quadcopter flight with exact derivatives.
//
// A designed path (position and yaw as functions of time) is sampled at knot
// spacing dt and smoothed by a uniform quintic B-spline (C^4: continuous
// acceleration, jerk and snap, so body rates and angular accelerations are
// continuous as in a real flight). The attitude follows from differential
// flatness of the quadrotor (Mellinger & Kumar, ICRA 2011): the thrust axis
// z_body is parallel to a + g e_z, and the heading is the yaw psi. Body rates
// come from the rotation's derivative, so the IMU synthesised from this
// trajectory is consistent with it by construction.

#include <Eigen/Geometry>
#include <functional>
#include <vector>

namespace aploop::sim {

/// Designed path sample: where the robot should be and its heading.
struct Waypoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;  ///< [rad], unwrapped (may exceed pi)
};

/// Path design: flight time [s] -> waypoint. Called on [0, duration] only.
using PathDesign = std::function<Waypoint(double t)>;

/// Full kinematic state at one time.
struct FlightState {
  double t = 0.0;
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  Eigen::Vector3d velocity_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity_body = Eigen::Vector3d::Zero();
};

inline constexpr double kGravity = 9.81;  ///< [m/s^2], world z up

class FlightTrajectory {
 public:
  /// Samples `design` every `knot_dt` seconds over [0, duration] (held
  /// constant outside, so the flight starts and ends at rest).
  FlightTrajectory(const PathDesign& design, double duration, double knot_dt = 0.1);

  [[nodiscard]] double duration() const { return duration_; }
  /// Position and its derivatives (order 0..4) at t, world frame.
  [[nodiscard]] Eigen::Vector3d position(double t, int derivative = 0) const;
  [[nodiscard]] double yaw(double t, int derivative = 0) const;
  /// Attitude R_world_body from flatness.
  [[nodiscard]] Eigen::Matrix3d attitude(double t) const;
  [[nodiscard]] FlightState state(double t) const;
  /// Path length of the smoothed trajectory (numerically, 1 ms steps).
  [[nodiscard]] double path_length() const;

 private:
  double basis(double x, int derivative) const;
  double duration_, dt_;
  double t0_;  ///< time of control point 0
  std::vector<Eigen::Vector3d> points_;
  std::vector<double> yaws_;
};

}  // namespace aploop::sim
