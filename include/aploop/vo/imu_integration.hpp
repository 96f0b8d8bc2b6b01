#pragma once
// IMU-only helpers shared by the EKF and the VO front end (the SO(3) maps
// they use are aploop/core/lie.hpp's, right perturbation R = R_hat *
// Exp(dtheta), the convention of vo_motion.hpp): the gyro integration that
// the VO uses as a rotation prior between two frames, and the static
// alignment that gives roll and pitch from gravity before take-off.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>

#include "aploop/vo/imu_sample.hpp"

namespace aploop::vo {

/// Delta q = R_body(t0)^T R_body(t1), the rotation of the body at t1 in the
/// body at t0 (the convention of VoMotion::rotation), from the gyro with
/// `gyro_bias` removed. Rates are linear between samples and held before
/// the first and after the last one; non-finite and out-of-order samples
/// are skipped. Throws Error when t1 < t0 or no sample is usable.
Eigen::Quaterniond integrate_rotation(std::span<const ImuSample> samples, double t0, double t1,
                                      const Eigen::Vector3d& gyro_bias = Eigen::Vector3d::Zero());

/// Roll and pitch from the mean specific force of a robot at rest (yaw set
/// to 0, since gravity says nothing about heading), and the mean gyro as a
/// first gyro-bias estimate.
struct StaticAlignment {
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_accel = Eigen::Vector3d::Zero();
  double accel_spread = 0.0;  ///< RMS deviation of |accel| from its mean [m/s^2].
  std::size_t used = 0;       ///< Finite samples averaged.
};

/// Throws Error when no sample is finite or the mean specific force is
/// close to zero (free fall: no gravity direction).
StaticAlignment align_static(std::span<const ImuSample> samples);

}  // namespace aploop::vo
