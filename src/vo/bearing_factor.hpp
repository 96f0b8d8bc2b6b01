#pragma once
// Private to the vo module (Ceres). The visual residual of the keyframe
// window (issue 14): a feature first seen in anchor keyframe a with unit
// bearing b_a (camera frame) at inverse depth rho, observed in keyframe j
// with unit bearing b_j. With the body poses (R_a, p_a), (R_j, p_j) in the
// world and the camera mount (R_bc, t_bc), the homogeneous point
//   h_w  = rho p_a + R_a (rho t_bc + R_bc b_a)          (= rho X_world)
//   h_cj = R_bc^T (R_j^T (h_w - rho p_j) - rho t_bc)    (= rho X_cam_j)
// stays finite for far points (rho -> 0). The residual is the direction of
// h_cj in the tangent plane of b_j (two orthonormal vectors perpendicular to
// b_j), divided by sigma [rad]: a bearing error, so it works for any camera
// model, the omnidirectional one included, without its projection.
// Parameters: q_a (4, Eigen x y z w, RightQuaternionManifold), p_a (3),
// q_j (4), p_j (3), rho (1); Jacobians by automatic differentiation.

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace aploop::vo {

ceres::CostFunction* make_bearing_cost(const Eigen::Vector3d& anchor_bearing,
                                       const Eigen::Vector3d& observed_bearing,
                                       const Eigen::Isometry3d& T_body_cam, double sigma_rad);

/// The unwhitened residual [rad] for given states (tests, outlier checks).
Eigen::Vector2d bearing_error(const Eigen::Vector3d& anchor_bearing,
                              const Eigen::Vector3d& observed_bearing,
                              const Eigen::Isometry3d& T_body_cam,
                              const Eigen::Isometry3d& T_world_anchor_body,
                              const Eigen::Isometry3d& T_world_body_j, double rho);

}  // namespace aploop::vo
