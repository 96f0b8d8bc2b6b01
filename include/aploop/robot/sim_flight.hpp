#pragma once
// A closed-loop flight in simulation: sim::Quadrotor flies a designed path
// under the cascaded controller and the quad-X mixer, which see only the
// estimate. The estimator gets a simulated IMU (the vehicle's body rate and
// specific force with sim::ImuNoise white noise and a constant per-seed
// bias) and, at camera rate, either
// - pose fixes (the true pose with Gaussian noise) fused by the
//   PoseImuFilter: a stand-in for EVO + EKF, or
// - with a renderer, EVO itself: frames rendered at the true pose go
//   through vo::Odometry and its results into the EvoEkf, each
//   `pose_latency_s` after its exposure (the modelled readout + EVO time).
// One thread, fixed rates, seeded: the same flight every time. The robot
// graph runs the same parts as nodes (robots/*.yaml); this loop is the
// reference for tests and bench/robot_flight.

#include <limits>
#include <optional>
#include <vector>

#include "aploop/eval/trajectory.hpp"
#include "aploop/robot/evo_ekf.hpp"
#include "aploop/robot/flight_supervisor.hpp"
#include "aploop/robot/pose_imu_filter.hpp"
#include "aploop/robot/quad_controller.hpp"
#include "aploop/sim/flight_trajectory.hpp"
#include "aploop/sim/imu.hpp"
#include "aploop/sim/quadrotor.hpp"

namespace aploop::sim {
class Renderer;
}
namespace aploop::camera {
struct MountedCamera;
}

namespace aploop::robot {

struct SimFlightOptions {
  double physics_rate_hz = 1000.0;  ///< Vehicle integration.
  double imu_rate_hz = 200.0;
  double pose_rate_hz = 30.0;  ///< Camera rate: one pose fix per frame.
  double control_rate_hz = 400.0;
  double pose_sigma_m = 0.01;     ///< Pose fix noise, position [m] per axis.
  double pose_sigma_rad = 0.005;  ///< ... attitude [rad] per axis.
  /// Age of a pose fix when it arrives [s] (camera exposure to EKF output).
  double pose_latency_s = 0.0;
  sim::ImuNoise imu_noise;
  unsigned seed = 1;
  double settle_s = 1.0;  ///< Hold the final setpoint this long after the path.
  /// Pose fixes stop at this time [s] (a lost EVO); infinity: never.
  double pose_dropout_s = std::numeric_limits<double>::infinity();
  FlightSupervisorOptions supervisor;
  sim::QuadrotorParams vehicle;
  QuadControllerOptions controller;
  PoseImuFilterOptions filter;
  /// EVO instead of pose fixes: frames from `renderer` (of `camera`; both
  /// must outlive fly()) at the true pose. Null: pose fixes.
  const sim::Renderer* renderer = nullptr;
  const camera::MountedCamera* camera = nullptr;
  EvoEkfOptions evo_ekf;
  [[nodiscard]] std::string validate(std::string_view owner = "flight") const;
};

struct SimFlightResult {
  eval::Trajectory truth, estimate, intended;      ///< At the control rate.
  double tracking_rmse_m = 0, tracking_max_m = 0;  ///< True position vs intended path.
  double estimate_rmse_m = 0;                      ///< Estimate vs truth.
  double landing_error_m = 0;                      ///< True end position vs true start.
  double min_voltage = 0;
  std::size_t saturated_steps = 0;      ///< Control steps with a rotor at a limit.
  std::vector<double> control_step_s;   ///< Wall time of each estimate+control+mix step.
  std::optional<double> landing_since;  ///< When the supervisor started a landing.
  bool halted = false;                  ///< ... and stopped the motors after it.
  double landing_estimate_error_m = 0;  ///< Estimated vs true end position.
  std::optional<EvoEkfCounters> evo;    ///< With EVO: what the EKF fused.
  double evo_scale = 0;                 ///< ... and its final lambda.
};

SimFlightResult fly(const sim::FlightTrajectory& path, const SimFlightOptions& options);

}  // namespace aploop::robot
