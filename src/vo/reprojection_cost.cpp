#include "reprojection_cost.hpp"

#include "aploop/core/lie.hpp"

namespace aploop::vo {

namespace {
// Writes the residual for the homogeneous point h; returns false (with the
// fixed invalid residual) when h has no valid projection.
bool residual_of(const camera::CameraModel& camera, const Eigen::Vector3d& h,
                 const Eigen::Vector2d& observed, double inv_sigma, double* residuals,
                 camera::JacobianPixelPoint* jac) {
  const auto projection = camera.project(h, jac);
  if (!projection.valid || !h.allFinite() || h.squaredNorm() < 1e-24) {
    residuals[0] = residuals[1] = kInvalidResidual;
    return false;
  }
  residuals[0] = (projection.pixel.x() - observed.x()) * inv_sigma;
  residuals[1] = (projection.pixel.y() - observed.y()) * inv_sigma;
  return true;
}
}  // namespace

Eigen::Isometry3d apply_increment(const Eigen::Isometry3d& predicted, const Eigen::Vector3d& w,
                                  const Eigen::Vector3d& dt) {
  // Re-orthonormalised: poses feed the next prediction (constant velocity
  // uses R_prev^T R_cur), which would amplify round-off frame after frame.
  const Eigen::Quaterniond q(predicted.linear() * so3::exp(w));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.normalized().toRotationMatrix();
  pose.translation() = predicted.translation() + dt;
  return pose;
}

FixedFrameCost::FixedFrameCost(const camera::CameraModel& camera, const Eigen::Isometry3d& anchor,
                               const Eigen::Vector3d& anchor_bearing,
                               const Eigen::Isometry3d& frame, const Eigen::Vector2d& observed,
                               double sigma_px)
    : camera_(&camera),
      a_(frame.linear().transpose() * anchor.linear() * anchor_bearing),
      c_(frame.linear().transpose() * (anchor.translation() - frame.translation())),
      observed_(observed),
      inv_sigma_(1.0 / sigma_px) {}

bool FixedFrameCost::Evaluate(double const* const* parameters, double* residuals,
                              double** jacobians) const {
  const double rho = parameters[0][0];
  const Eigen::Vector3d h = a_ + rho * c_;
  camera::JacobianPixelPoint jac;
  const bool ok = residual_of(*camera_, h, observed_, inv_sigma_, residuals,
                              jacobians && jacobians[0] ? &jac : nullptr);
  if (jacobians && jacobians[0]) {
    Eigen::Map<Eigen::Vector2d> d_rho(jacobians[0]);
    if (ok) {
      d_rho = inv_sigma_ * jac * c_;
    } else {
      d_rho.setZero();
    }
  }
  return true;
}

CurrentFrameCost::CurrentFrameCost(const camera::CameraModel& camera,
                                   const Eigen::Isometry3d& anchor,
                                   const Eigen::Vector3d& anchor_bearing,
                                   const Eigen::Isometry3d& predicted,
                                   const Eigen::Vector2d& observed, double sigma_px)
    : camera_(&camera),
      anchor_point_(anchor.linear() * anchor_bearing),
      anchor_origin_(anchor.translation()),
      predicted_(predicted),
      observed_(observed),
      inv_sigma_(1.0 / sigma_px) {}

bool CurrentFrameCost::Evaluate(double const* const* parameters, double* residuals,
                                double** jacobians) const {
  const Eigen::Map<const Eigen::Vector3d> w(parameters[0]);
  const Eigen::Map<const Eigen::Vector3d> dt(parameters[1]);
  const double rho = parameters[2][0];
  const Eigen::Matrix3d exp_minus_w = so3::exp(-w);
  const Eigen::Matrix3d rt = exp_minus_w * predicted_.linear().transpose();  // R_j^T
  const Eigen::Vector3d t_j = predicted_.translation() + dt;
  const Eigen::Vector3d x = anchor_point_ + rho * (anchor_origin_ - t_j);
  const Eigen::Vector3d h = rt * x;
  const bool want = jacobians != nullptr;
  camera::JacobianPixelPoint jac;
  const bool ok = residual_of(*camera_, h, observed_, inv_sigma_, residuals, want ? &jac : nullptr);
  if (!want) return true;
  const Eigen::Matrix<double, 2, 3> jac_scaled = inv_sigma_ * jac;
  if (jacobians[0]) {
    Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> d_w(jacobians[0]);
    if (ok) {
      // d(Exp(-w) y)/dw = Exp(-w) [y]x Jr(-w), y = R_pred^T x.
      const Eigen::Vector3d y = predicted_.linear().transpose() * x;
      d_w = jac_scaled * exp_minus_w * so3::hat(y) * so3::right_jacobian(-w);
    } else {
      d_w.setZero();
    }
  }
  if (jacobians[1]) {
    Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> d_t(jacobians[1]);
    if (ok) {
      d_t = -rho * jac_scaled * rt;
    } else {
      d_t.setZero();
    }
  }
  if (jacobians[2]) {
    Eigen::Map<Eigen::Vector2d> d_rho(jacobians[2]);
    if (ok) {
      d_rho = jac_scaled * rt * (anchor_origin_ - t_j);
    } else {
      d_rho.setZero();
    }
  }
  return true;
}

}  // namespace aploop::vo
