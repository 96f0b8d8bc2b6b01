#pragma once
// Test support, private to the vo module: a synthetic flight like the urban
// canyon's street (issue 14) for the keyframe-window tests. 3 m/s along x,
// 3 cm side and 1.5 cm height waves (accelerations below 0.07 m/s^2, so the
// accelerometer sees the scale only weakly), yaw oscillating by 0.1 rad,
// points on two walls 5 m either side.

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "aploop/vo/imu_sample.hpp"

namespace aploop::vo::street {

constexpr double kG = 9.81;

struct TruthState {
  Eigen::Matrix3d R;
  Eigen::Vector3d p, v, a, omega;  // a: world acceleration, omega: body rate
};

inline TruthState at(double t) {
  TruthState s;
  const double yaw = 0.1 * std::sin(0.7 * t), yaw_rate = 0.07 * std::cos(0.7 * t);
  s.R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  s.omega = Eigen::Vector3d(0, 0, yaw_rate);
  s.p = Eigen::Vector3d(3 * t, 0.03 * std::sin(1.5 * t), 1.5 + 0.015 * std::sin(2 * t));
  s.v = Eigen::Vector3d(3, 0.045 * std::cos(1.5 * t), 0.03 * std::cos(2 * t));
  s.a = Eigen::Vector3d(0, -0.0675 * std::sin(1.5 * t), -0.06 * std::sin(2 * t));
  return s;
}

/// 200 Hz samples of the flight, exact (noise_scale 0) or with white noise
/// of `noise_scale` times the given densities, drawn from `seed`.
inline std::vector<ImuSample> imu(double duration, double gyro_density = 0,
                                  double accel_density = 0, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01;
  const double rate = 200;
  std::vector<ImuSample> out;
  for (int k = 0; k <= static_cast<int>(duration * rate) + 2; ++k) {
    const double t = k / rate;
    const TruthState s = at(t);
    ImuSample m{t, s.omega, s.R.transpose() * (s.a + Eigen::Vector3d(0, 0, kG))};
    // One draw per statement: the order of draws is the same on every
    // compiler (docs/development.md, random draws).
    for (int a = 0; a < 3; ++a) {
      const double g = n01(rng);
      const double f = n01(rng);
      m.gyro(a) += gyro_density * std::sqrt(rate) * g;
      m.accel(a) += accel_density * std::sqrt(rate) * f;
    }
    out.push_back(m);
  }
  return out;
}

inline std::vector<Eigen::Vector3d> walls(int n) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(-5, 40), z(0, 6), side(0, 1);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    // Drawn z, side, x: the order GCC on x86-64 gave the one-line form the
    // first tests used (docs/development.md, random draws).
    const double pz = z(rng);
    const double py = side(rng) < 0.5 ? -5 : 5;
    const double px = x(rng);
    pts.emplace_back(px, py, pz);
  }
  return pts;
}

}  // namespace aploop::vo::street
