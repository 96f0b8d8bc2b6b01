#pragma once
// One inertial measurement in the body (IMU) frame, as EuRoC's imu0 stores it.

#include <Eigen/Core>
#include <cmath>

namespace aploop::vo {

struct ImuSample {
  double t = 0;                                     ///< Time [s].
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   ///< Angular rate [rad/s].
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  ///< Specific force [m/s^2].

  /// No field is NaN or infinite (a glitching sensor or a broken file).
  bool finite() const { return std::isfinite(t) && gyro.allFinite() && accel.allFinite(); }
};

}  // namespace aploop::vo
