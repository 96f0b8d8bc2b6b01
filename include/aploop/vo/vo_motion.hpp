#pragma once
// The visual-odometry measurement handed to the EKF: the body's motion from
// the previous frame to the current one, in the previous body frame, with the
// covariance from the motion-and-depth solution. The translation has the VO's
// own (arbitrary, slowly drifting) scale.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace aploop::vo {

struct VoMotion {
  double t_prev = 0;  ///< Stamp of the previous frame [s].
  double t = 0;       ///< Stamp of the current frame [s].
  /// R_prev^T * R_cur: rotation of the current body frame in the previous one.
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  /// R_prev^T * (p_cur - p_prev) in VO units.
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  /// Covariance of [translation; rotation error] (rotation error as a
  /// right-multiplied rotation vector: R = R_meas * Exp(dtheta)).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
};

}  // namespace aploop::vo
