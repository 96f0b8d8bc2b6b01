#pragma once
// Test helper: a pose from a rotation vector and a translation.

#include <Eigen/Geometry>

#include "aploop/core/lie.hpp"

namespace aploop::vo::testing {

inline Eigen::Isometry3d pose_of(const Eigen::Vector3d& rotation_vector,
                                 const Eigen::Vector3d& translation) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = so3::exp(rotation_vector);
  pose.translation() = translation;
  return pose;
}

}  // namespace aploop::vo::testing
