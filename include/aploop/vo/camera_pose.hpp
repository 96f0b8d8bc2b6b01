#pragma once
// The camera pose of the VO window (world <- camera).

#include <Eigen/Core>

namespace aploop::vo {

/// Camera pose in the VO world: p_world = rotation * p_cam + translation.
struct CameraPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  [[nodiscard]] Eigen::Vector3d to_world(const Eigen::Vector3d& p_cam) const {
    return rotation * p_cam + translation;
  }
  [[nodiscard]] Eigen::Vector3d to_camera(const Eigen::Vector3d& p_world) const {
    return rotation.transpose() * (p_world - translation);
  }
};

}  // namespace aploop::vo
