#pragma once
// Private to the vo module (Ceres). The preintegrated IMU between two
// keyframe states as a Ceres cost, for the keyframe window: the 9
// preintegration residuals of ImuPreintegration::residual (Forster et al.
// 2017, eq. 45) and the 6 bias random-walk residuals b_j - b_i, whitened by
// the square root of their information. Parameter blocks per keyframe:
// attitude q (Eigen's x, y, z, w order, on RightQuaternionManifold),
// position p (3) and speed-bias [v, bg, ba] (9), all in the world.

#include <ceres/ceres.h>

#include <Eigen/Core>

#include "aploop/vo/imu_preintegration.hpp"

namespace aploop::vo {

/// Unit quaternions with the right perturbation of lie.hpp: Plus(q, d) =
/// q * Exp(d), so the residual Jacobians with respect to dphi are used as
/// they are (ImuFactor maps them to the ambient quaternion exactly).
class RightQuaternionManifold : public ceres::Manifold {
 public:
  [[nodiscard]] int AmbientSize() const override { return 4; }
  [[nodiscard]] int TangentSize() const override { return 3; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
  /// d(q * Exp(d)) / dd at d = 0, 4 x 3 row-major (x, y, z, w rows).
  static Eigen::Matrix<double, 4, 3> plus_jacobian(const double* q);
};

class ImuFactor : public ceres::SizedCostFunction<15, 4, 3, 9, 4, 3, 9> {
 public:
  /// Keeps a copy of `pre`; `gravity` is the world gravity vector.
  ImuFactor(const ImuPreintegration& pre, const Eigen::Vector3d& gravity);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  ImuPreintegration pre_;
  Eigen::Vector3d gravity_;
  Eigen::Matrix<double, 15, 15> sqrt_information_;  ///< upper-triangular L^T of the information
};

}  // namespace aploop::vo
