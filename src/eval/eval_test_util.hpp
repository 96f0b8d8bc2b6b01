#pragma once
// Synthetic trajectories with known answers for the eval tests.
#include <cmath>

#include "aploop/eval/trajectory.hpp"

namespace aploop::eval::testing {

/// A helix-like flight with varying attitude, `n` poses at 30 Hz from t0.
inline Trajectory wavy_flight(int n = 300, double t0 = 100.0) {
  Trajectory t;
  for (int k = 0; k < n; ++k) {
    const double s = k / 30.0;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(2.0 * std::cos(0.4 * s) + 0.3 * s, 1.5 * std::sin(0.5 * s),
                                      1.0 + 0.2 * std::sin(1.3 * s));
    T.linear() = (Eigen::AngleAxisd(0.4 * s, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(0.1 * std::sin(s), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    t.stamps.push_back(t0 + s);
    t.poses.push_back(T);
  }
  return t;
}

/// Applies p -> s R p + t to every pose (rotation composed).
inline Trajectory transformed(const Trajectory& in, const Eigen::Matrix3d& R,
                              const Eigen::Vector3d& t, double s) {
  Trajectory out = in;
  for (auto& T : out.poses) {
    T.translation() = s * R * T.translation() + t;
    T.linear() = R * T.linear();
  }
  return out;
}

}  // namespace aploop::eval::testing
