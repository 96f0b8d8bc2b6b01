#include "body_motion.hpp"

#include "aploop/core/lie.hpp"

namespace aploop::vo {

VoMotion body_motion(const Eigen::Isometry3d& T_body_cam, const Eigen::Isometry3d& T_cam_body,
                     const Eigen::Isometry3d& T_world_cprev, const Eigen::Isometry3d& T_world_ccur,
                     const Eigen::Matrix<double, 6, 6>& covariance, double t_prev, double t) {
  const Eigen::Isometry3d rel_c = T_world_cprev.inverse() * T_world_ccur;
  const Eigen::Isometry3d rel_b = T_body_cam * rel_c * T_cam_body;
  Eigen::Matrix<double, 6, 6> jac = Eigen::Matrix<double, 6, 6>::Zero();
  jac.topLeftCorner<3, 3>() = T_body_cam.linear() * T_world_cprev.linear().transpose();
  jac.topRightCorner<3, 3>() =
      rel_b.linear() * so3::hat(T_body_cam.translation()) * T_body_cam.linear();
  jac.bottomRightCorner<3, 3>() = T_body_cam.linear();
  VoMotion m;
  m.t_prev = t_prev;
  m.t = t;
  m.rotation = Eigen::Quaterniond(rel_b.linear()).normalized();
  m.translation = rel_b.translation();
  m.covariance = jac * covariance * jac.transpose();
  return m;
}

}  // namespace aploop::vo
