#pragma once
// SO(3) and SE(3) in one place (Sola, Deray, Atchuthan, "A micro Lie theory
// for state estimation in robotics", 2018; Forster et al. 2017, eq. 8 for
// the right Jacobian). Rotation vectors phi, right perturbations
// R = R_hat * Exp(dphi), and the frame naming of design.md: T_a_b maps
// points from frame b to frame a (p_a = T_a_b * p_b).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace aploop {

using Vector6d = Eigen::Matrix<double, 6, 1>;

namespace so3 {
/// [w]x, the cross-product matrix: hat(a) * b == a.cross(b).
Eigen::Matrix3d hat(const Eigen::Vector3d& w);
/// Rotation vector -> unit quaternion (exact, with a series near zero).
Eigen::Quaterniond exp_quaternion(const Eigen::Vector3d& phi);
/// Rotation vector -> rotation matrix.
Eigen::Matrix3d exp(const Eigen::Vector3d& phi);
/// Unit quaternion -> rotation vector of angle in [0, pi].
Eigen::Vector3d log(const Eigen::Quaterniond& q);
/// Rotation matrix -> rotation vector of angle in [0, pi].
Eigen::Vector3d log(const Eigen::Matrix3d& R);
/// Right Jacobian Jr(phi): Exp(phi + d) ~= Exp(phi) Exp(Jr(phi) d).
Eigen::Matrix3d right_jacobian(const Eigen::Vector3d& phi);
/// Jr(phi)^-1: Log(Exp(phi) Exp(d)) ~= phi + Jr^-1(phi) d.
Eigen::Matrix3d right_jacobian_inverse(const Eigen::Vector3d& phi);
/// Left Jacobian Jl(phi) = Jr(-phi): Exp(phi + d) ~= Exp(Jl(phi) d) Exp(phi).
Eigen::Matrix3d left_jacobian(const Eigen::Vector3d& phi);
}  // namespace so3

namespace se3 {
/// xi = (rho, phi) -> T, with T.linear() = Exp(phi) and
/// T.translation() = Jl(phi) * rho (the group exponential).
Eigen::Isometry3d exp(const Vector6d& xi);
/// Inverse of exp: T -> (rho, phi).
Vector6d log(const Eigen::Isometry3d& T);
}  // namespace se3

}  // namespace aploop
