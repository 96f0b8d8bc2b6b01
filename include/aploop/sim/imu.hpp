#pragma once
// IMU synthesis consistent with a FlightTrajectory: the gyroscope measures
// the body rate, the accelerometer the specific force R^T (a - g), both with
// white noise and a bias random walk (the continuous-time model of Kalibr /
// EuRoC sensor.yaml: noise densities and random walks), one seeded
// generator per sensor.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/sim/flight_trajectory.hpp"

namespace aploop::sim {

struct ImuNoise {
  // Defaults resemble an MPU-6050 class MEMS sensor. Noise densities are the
  // datasheet's (gyro 0.005 deg/s/sqrt(Hz), accel 400 ug/sqrt(Hz)); the bias
  // random walks are not in the datasheet and are typical MEMS values.
  double gyro_noise_density = 8.73e-5;   ///< [rad/s/sqrt(Hz)]
  double gyro_random_walk = 2.0e-5;      ///< [rad/s^2/sqrt(Hz)]
  double accel_noise_density = 3.92e-3;  ///< [m/s^2/sqrt(Hz)]
  double accel_random_walk = 6.0e-4;     ///< [m/s^3/sqrt(Hz)]
  double gyro_bias_sigma = 0.005;        ///< Initial bias, per axis std [rad/s].
  double accel_bias_sigma = 0.05;        ///< Initial bias, per axis std [m/s^2].
  /// Empty when valid, else names the field.
  [[nodiscard]] std::string validate(std::string_view owner = "imu") const;
  /// All zero: the ideal IMU.
  static ImuNoise none();
};

struct ImuSample {
  double t = 0.0;
  Eigen::Vector3d gyro, accel;            ///< measured, body frame
  Eigen::Vector3d gyro_bias, accel_bias;  ///< true biases at t
};

/// Samples at `rate_hz` over [0, trajectory.duration()]. `seed` seeds the
/// gyro and accelerometer generators (seed and seed + 1).
std::vector<ImuSample> synthesize_imu(const FlightTrajectory& trajectory, double rate_hz,
                                      const ImuNoise& noise, unsigned seed);

}  // namespace aploop::sim
