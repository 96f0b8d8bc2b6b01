#pragma once
// Private to the vo module (Ceres types stay out of include/).
//
// The image-space error of the thesis's motion-and-depth estimation (spec
// vo.md, "inverse estimation"): a feature seen first in its anchor frame a
// with unit bearing b_a is a world point at depth d = 1/rho along b_a; its
// predicted pixel in frame j is project(T_cj_w * T_w_ca * (b_a / rho)), and
// the residual is (predicted - observed) / sigma.
//
// Inverse depth rather than depth: the homogeneous form
//   h = R_j^T (R_a b_a + rho (t_a - t_j))
// projects like the point itself (the camera models only use directions),
// stays finite for far points (rho -> 0 is a point at infinity, common in an
// omnidirectional view of a city) and is close to linear in rho.
//
// Two residuals share this geometry:
// - FixedFrameCost: frame j is an older frame whose pose is fixed; the only
//   parameter is rho (1).
// - CurrentFrameCost: frame j is the frame being solved; parameters are the
//   rotation increment w (3), the translation increment dt (3) and rho (1),
//   with R_j = R_pred * Exp(w), t_j = t_pred + dt. The increment is a plain
//   Euclidean block, so no manifold is needed and the analytic Jacobians use
//   the right Jacobian of SO(3) at any w.

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aploop/camera/camera_model.hpp"

namespace aploop::vo {

/// Residual value returned when the point falls outside the camera's domain:
/// large (so robust losses treat it as an outlier) but finite, with zero
/// Jacobians, so one bad feature cannot poison the solve.
inline constexpr double kInvalidResidual = 50.0;

class FixedFrameCost : public ceres::SizedCostFunction<2, 1> {
 public:
  FixedFrameCost(const camera::CameraModel& camera, const Eigen::Isometry3d& anchor,
                 const Eigen::Vector3d& anchor_bearing, const Eigen::Isometry3d& frame,
                 const Eigen::Vector2d& observed, double sigma_px);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const camera::CameraModel* camera_;
  Eigen::Vector3d a_;  ///< R_j^T R_a b_a
  Eigen::Vector3d c_;  ///< R_j^T (t_a - t_j)
  Eigen::Vector2d observed_;
  double inv_sigma_;
};

class CurrentFrameCost : public ceres::SizedCostFunction<2, 3, 3, 1> {
 public:
  CurrentFrameCost(const camera::CameraModel& camera, const Eigen::Isometry3d& anchor,
                   const Eigen::Vector3d& anchor_bearing, const Eigen::Isometry3d& predicted,
                   const Eigen::Vector2d& observed, double sigma_px);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const camera::CameraModel* camera_;
  Eigen::Vector3d anchor_point_;   ///< R_a b_a
  Eigen::Vector3d anchor_origin_;  ///< t_a
  Eigen::Isometry3d predicted_;
  Eigen::Vector2d observed_;
  double inv_sigma_;
};

/// The pose of the current frame for a given increment (w, dt).
Eigen::Isometry3d apply_increment(const Eigen::Isometry3d& predicted, const Eigen::Vector3d& w,
                                  const Eigen::Vector3d& dt);

}  // namespace aploop::vo
