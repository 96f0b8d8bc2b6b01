#pragma once
// Private to the vo module. The camera motion of the VO turned into the body
// motion the EKF takes (vo_motion.hpp).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aploop/vo/vo_motion.hpp"

namespace aploop::vo {

/// The body motion prev -> cur for the EKF, with the covariance of the
/// current camera pose ([dt world; w right]) mapped through the Jacobian of
/// T_b_prev_b_cur = T_body_cam * (T_world_cprev^-1 * T_world_ccur) * T_cam_body.
VoMotion body_motion(const Eigen::Isometry3d& T_body_cam, const Eigen::Isometry3d& T_cam_body,
                     const Eigen::Isometry3d& T_world_cprev, const Eigen::Isometry3d& T_world_ccur,
                     const Eigen::Matrix<double, 6, 6>& covariance, double t_prev, double t);

}  // namespace aploop::vo
