#pragma once
// Matrix forms of the SO(3) maps in imu_integration.hpp, for the motion
// solver's analytic Jacobians (one implementation of the maps, two views).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aploop/vo/imu_integration.hpp"

namespace aploop::vo::so3 {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& w) { return vo::skew(w); }
inline Eigen::Matrix3d exp(const Eigen::Vector3d& w) { return so3_exp(w).toRotationMatrix(); }
inline Eigen::Vector3d log(const Eigen::Matrix3d& r) { return so3_log(Eigen::Quaterniond(r)); }
/// Jr(w): Exp(w + d) ~= Exp(w) * Exp(Jr(w) * d).
inline Eigen::Matrix3d right_jacobian(const Eigen::Vector3d& w) { return so3_right_jacobian(w); }

}  // namespace aploop::vo::so3
