#include "aploop/core/lie.hpp"

#include <cmath>

namespace aploop {
namespace so3 {

Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

Eigen::Quaterniond exp_quaternion(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const double half = 0.5 * theta;
  // sin(x/2)/x by its Taylor series where the division would lose digits.
  const double k = theta < 1e-6 ? 0.5 - theta * theta / 48.0 : std::sin(half) / theta;
  Eigen::Quaterniond q(std::cos(half), k * phi.x(), k * phi.y(), k * phi.z());
  return q.normalized();
}

Eigen::Matrix3d exp(const Eigen::Vector3d& phi) { return exp_quaternion(phi).toRotationMatrix(); }

Eigen::Vector3d log(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // same rotation, angle <= pi
  const double n = q.vec().norm();
  if (n < 1e-9) return (2.0 / q.w()) * q.vec();  // theta/sin(theta/2) -> 2/cos
  const double theta = 2.0 * std::atan2(n, q.w());
  return (theta / n) * q.vec();
}

Eigen::Vector3d log(const Eigen::Matrix3d& R) { return log(Eigen::Quaterniond(R)); }

Eigen::Matrix3d right_jacobian(const Eigen::Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  const Eigen::Matrix3d phi_hat = hat(phi);
  if (t2 < 1e-10) return Eigen::Matrix3d::Identity() - 0.5 * phi_hat + phi_hat * phi_hat / 6.0;
  const double t = std::sqrt(t2);
  return Eigen::Matrix3d::Identity() - (1.0 - std::cos(t)) / t2 * phi_hat +
         (t - std::sin(t)) / (t2 * t) * phi_hat * phi_hat;
}

Eigen::Matrix3d right_jacobian_inverse(const Eigen::Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  const Eigen::Matrix3d phi_hat = hat(phi);
  if (t2 < 1e-10) return Eigen::Matrix3d::Identity() + 0.5 * phi_hat + phi_hat * phi_hat / 12.0;
  const double t = std::sqrt(t2);
  return Eigen::Matrix3d::Identity() + 0.5 * phi_hat +
         (1.0 / t2 - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t))) * phi_hat * phi_hat;
}

Eigen::Matrix3d left_jacobian(const Eigen::Vector3d& phi) { return right_jacobian(-phi); }

}  // namespace so3

namespace se3 {

Eigen::Isometry3d exp(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>(), phi = xi.tail<3>();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = so3::exp(phi);
  pose.translation() = so3::left_jacobian(phi) * rho;
  return pose;
}

Vector6d log(const Eigen::Isometry3d& T) {
  const Eigen::Vector3d phi = so3::log(Eigen::Matrix3d(T.linear()));
  Vector6d xi;
  xi.tail<3>() = phi;
  xi.head<3>() = so3::left_jacobian(phi).inverse() * T.translation();
  return xi;
}

}  // namespace se3
}  // namespace aploop
