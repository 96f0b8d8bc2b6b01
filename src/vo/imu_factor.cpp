#include "imu_factor.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "aploop/core/lie.hpp"

namespace aploop::vo {

bool RightQuaternionManifold::Plus(const double* x, const double* delta,
                                   double* x_plus_delta) const {
  const Eigen::Map<const Eigen::Quaterniond> q(x);
  const Eigen::Map<const Eigen::Vector3d> d(delta);
  Eigen::Map<Eigen::Quaterniond> out(x_plus_delta);
  out = (q * so3::exp_quaternion(d)).normalized();
  return true;
}

Eigen::Matrix<double, 4, 3> RightQuaternionManifold::plus_jacobian(const double* x) {
  // q * (d/2, 1): the product's derivative in d is 1/2 times the first
  // three columns of the left-multiplication matrix of q.
  const double qx = x[0], qy = x[1], qz = x[2], qw = x[3];
  Eigen::Matrix<double, 4, 3> J;
  J << qw, -qz, qy,  //
      qz, qw, -qx,   //
      -qy, qx, qw,   //
      -qx, -qy, -qz;
  return 0.5 * J;
}

bool RightQuaternionManifold::PlusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> J(jacobian);
  J = plus_jacobian(x);
  return true;
}

bool RightQuaternionManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  const Eigen::Map<const Eigen::Quaterniond> qy(y), qx(x);
  Eigen::Map<Eigen::Vector3d> d(y_minus_x);
  d = so3::log(Eigen::Quaterniond(qx.conjugate() * qy));
  return true;
}

bool RightQuaternionManifold::MinusJacobian(const double* x, double* jacobian) const {
  // The pseudo-inverse of the Plus Jacobian: its columns are orthogonal
  // with norm 1/2 for a unit quaternion.
  Eigen::Map<Eigen::Matrix<double, 3, 4, Eigen::RowMajor>> J(jacobian);
  J = 4.0 * plus_jacobian(x).transpose();
  return true;
}

ImuFactor::ImuFactor(const ImuPreintegration& pre, const Eigen::Vector3d& gravity)
    : pre_(pre), gravity_(gravity) {
  Eigen::Matrix<double, 15, 15> cov = Eigen::Matrix<double, 15, 15>::Zero();
  cov.topLeftCorner<9, 9>() = pre.covariance();
  cov.bottomRightCorner<6, 6>() = pre.bias_walk_covariance();
  // A floor for the noise-free case keeps the whitening finite.
  cov += 1e-12 * Eigen::Matrix<double, 15, 15>::Identity();
  const Eigen::Matrix<double, 15, 15> info = cov.inverse();
  sqrt_information_ = Eigen::LLT<Eigen::Matrix<double, 15, 15>>(info).matrixU();
}

bool ImuFactor::Evaluate(double const* const* parameters, double* residuals,
                         double** jacobians) const {
  auto nav = [&](int q, int p, int sb) {
    NavState s;
    s.R = Eigen::Map<const Eigen::Quaterniond>(parameters[q]).normalized().toRotationMatrix();
    s.p = Eigen::Map<const Eigen::Vector3d>(parameters[p]);
    const Eigen::Map<const Eigen::Matrix<double, 9, 1>> x(parameters[sb]);
    s.v = x.segment<3>(0);
    s.bg = x.segment<3>(3);
    s.ba = x.segment<3>(6);
    return s;
  };
  const NavState i = nav(0, 1, 2), j = nav(3, 4, 5);
  const PreintegrationResidual res = pre_.residual(i, j, gravity_);
  Eigen::Matrix<double, 15, 1> r;
  r.head<9>() = res.r;
  r.segment<3>(9) = j.bg - i.bg;
  r.segment<3>(12) = j.ba - i.ba;
  Eigen::Map<Eigen::Matrix<double, 15, 1>> out(residuals);
  out = sqrt_information_ * r;
  if (jacobians == nullptr) return true;
  // Tangent Jacobians of the 15 residuals in [dphi, dv, dp, dbg, dba] per
  // state, then mapped onto the parameter blocks.
  Eigen::Matrix<double, 15, 15> Ji = Eigen::Matrix<double, 15, 15>::Zero(), Jj = Ji;
  Ji.topRows<9>() = res.J_i;
  Jj.topRows<9>() = res.J_j;
  Ji.block<6, 6>(9, 9) = -Eigen::Matrix<double, 6, 6>::Identity();
  Jj.block<6, 6>(9, 9) = Eigen::Matrix<double, 6, 6>::Identity();
  const Eigen::Matrix<double, 15, 15> Wi = sqrt_information_ * Ji, Wj = sqrt_information_ * Jj;
  auto fill = [&](const Eigen::Matrix<double, 15, 15>& W, int base) {
    using RowMajor15x4 = Eigen::Matrix<double, 15, 4, Eigen::RowMajor>;
    using RowMajor15x3 = Eigen::Matrix<double, 15, 3, Eigen::RowMajor>;
    using RowMajor15x9 = Eigen::Matrix<double, 15, 9, Eigen::RowMajor>;
    if (jacobians[base] != nullptr) {
      // Ambient Jacobian J_t P^+ with P the Plus Jacobian: Ceres multiplies
      // it by P, which gives back the tangent Jacobian J_t exactly.
      Eigen::Map<RowMajor15x4> J(jacobians[base]);
      J = W.leftCols<3>() * 4.0 *
          RightQuaternionManifold::plus_jacobian(parameters[base]).transpose();
    }
    if (jacobians[base + 1] != nullptr) {
      Eigen::Map<RowMajor15x3> J(jacobians[base + 1]);
      J = W.middleCols<3>(6);
    }
    if (jacobians[base + 2] != nullptr) {
      Eigen::Map<RowMajor15x9> J(jacobians[base + 2]);
      J.leftCols<3>() = W.middleCols<3>(3);
      J.rightCols<6>() = W.rightCols<6>();
    }
  };
  fill(Wi, 0);
  fill(Wj, 3);
  return true;
}

}  // namespace aploop::vo
