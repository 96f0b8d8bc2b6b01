#pragma once
// Small SO(3) helpers for the motion solver: exponential map and its right
// Jacobian (Chirikjian; Forster et al. 2017, eq. 8), needed for analytic
// Jacobians at a non-zero rotation increment.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace aploop::vo::so3 {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d s;
  s << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return s;
}

inline Eigen::Matrix3d exp(const Eigen::Vector3d& w) {
  const double theta = w.norm();
  if (theta < 1e-10) return Eigen::Matrix3d::Identity() + skew(w);
  return Eigen::AngleAxisd(theta, w / theta).toRotationMatrix();
}

inline Eigen::Vector3d log(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

/// Jr(w): Exp(w + d) ~= Exp(w) * Exp(Jr(w) * d).
inline Eigen::Matrix3d right_jacobian(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const Eigen::Matrix3d s = skew(w);
  if (theta2 < 1e-12) return Eigen::Matrix3d::Identity() - 0.5 * s;
  const double theta = std::sqrt(theta2);
  return Eigen::Matrix3d::Identity() - (1 - std::cos(theta)) / theta2 * s +
         (theta - std::sin(theta)) / (theta2 * theta) * s * s;
}

}  // namespace aploop::vo::so3
