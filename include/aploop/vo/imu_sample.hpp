#pragma once
// One inertial measurement in the body (IMU) frame, as EuRoC's imu0 stores it.

#include <Eigen/Core>

namespace aploop::vo {

struct ImuSample {
  double t = 0;                                     ///< Time [s].
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   ///< Angular rate [rad/s].
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  ///< Specific force [m/s^2].
};

}  // namespace aploop::vo
