#pragma once
// A simulated quadrotor as a device of the robot graph (type sim_quadrotor):
// sim::Quadrotor stepped to the graph clock by the vehicle node, with the
// sensors it carries (an IMU from the body rate and specific force, noisy
// pose fixes standing in for EVO + EKF) and its ESCs as Motors. Thread-safe:
// the vehicle, IMU, pose and motor nodes share it.

#include <Eigen/Geometry>
#include <array>
#include <deque>
#include <memory>
#include <mutex>
#include <random>

#include "aploop/robot/battery.hpp"
#include "aploop/robot/imu.hpp"
#include "aploop/robot/imu_decimator.hpp"
#include "aploop/robot/motors.hpp"
#include "aploop/sim/imu.hpp"
#include "aploop/sim/quadrotor.hpp"

namespace aploop::robot {

struct SimVehicleOptions {
  double physics_rate_hz = 1000.0;
  double imu_rate_hz = 200.0;
  double pose_sigma_m = 0.01;  ///< Pose fix noise per axis.
  double pose_sigma_rad = 0.005;
  sim::ImuNoise imu_noise;
  unsigned seed = 1;
  sim::QuadrotorParams vehicle;
  [[nodiscard]] std::string validate(std::string_view owner = "sim_quadrotor") const;
};

class SimVehicle : public std::enable_shared_from_this<SimVehicle> {
 public:
  /// Starts at rest at `start`, rotors at hover speed.
  SimVehicle(SimVehicleOptions options, const Eigen::Isometry3d& start);
  /// Integrates up to time t (physics steps; IMU samples at their rate). The
  /// first call only sets the vehicle's clock to t: the flight starts when
  /// the graph does.
  void advance_to(double t);
  /// The true pose with the fix noise, stamped now.
  [[nodiscard]] std::pair<double, Eigen::Isometry3d> pose_fix();
  [[nodiscard]] Eigen::Isometry3d true_pose() const;
  [[nodiscard]] double time() const;
  [[nodiscard]] double voltage() const;
  /// The throttles last commanded (zero after stop()).
  [[nodiscard]] std::array<double, 4> throttle() const;

  [[nodiscard]] std::shared_ptr<Imu> imu();
  [[nodiscard]] std::shared_ptr<Motors> motors();
  [[nodiscard]] std::shared_ptr<Battery> battery();
  [[nodiscard]] const sim::QuadrotorParams& params() const { return options_.vehicle; }

 private:
  class VehicleImu;
  class VehicleMotors;
  class VehicleBattery;
  Eigen::Vector3d gauss3(double sigma);
  SimVehicleOptions options_;
  mutable std::mutex mutex_;
  sim::Quadrotor quad_;
  std::array<double, 4> throttle_{};
  std::deque<ImuReading> imu_queue_;
  double next_imu_t_ = 0.0;
  ImuDecimator imu_mean_;  ///< The physics steps since the last IMU reading.
  bool started_ = false;
  std::mt19937 rng_;
  std::normal_distribution<double> n01_{0.0, 1.0};
  Eigen::Vector3d gyro_bias_, accel_bias_;
};

}  // namespace aploop::robot
