#pragma once
// On-manifold IMU preintegration between two keyframes (Forster, Carlone,
// Dellaert, Scaramuzza, "On-Manifold Preintegration for Real-Time
// Visual-Inertial Odometry", IEEE T-RO 33(1), 2017): the relative motion
// Delta R, Delta v, Delta p from the gyro and accelerometer samples between
// t_i and t_j with the biases they were integrated with, its 9x9 covariance,
// the Jacobians of the deltas with respect to the biases (so a bias change
// in an optimiser updates the deltas to first order instead of
// re-integrating), and the residual between two navigation states.
//
// Conventions (lie.hpp): right perturbations R = R_hat Exp(dphi); the error
// vector order is [rotation, velocity, position]. Gravity is a world vector
// (0, 0, -9.81 in a z-up world). The deltas are (Forster eq. 33)
//   Delta R_ij = R_i^T R_j,
//   Delta v_ij = R_i^T (v_j - v_i - g dt_ij),
//   Delta p_ij = R_i^T (p_j - p_i - v_i dt_ij - 1/2 g dt_ij^2).
// Each step uses the mean of two consecutive samples and the rotation at
// the middle of the step for the accelerometer (the midpoint rule; Forster's
// Euler step uses the rotation at its start, which is first order in the
// step and measurably worse at 200 Hz while turning).

#include <Eigen/Core>
#include <span>
#include <string>
#include <string_view>

#include "aploop/vo/imu_sample.hpp"

namespace aploop::vo {

/// Continuous-time IMU noise (the Kalibr / EuRoC sensor.yaml parameters).
struct PreintegrationNoise {
  double gyro_noise_density = 8.73e-5;   ///< [rad/s/sqrt(Hz)]
  double accel_noise_density = 3.92e-3;  ///< [m/s^2/sqrt(Hz)]
  double gyro_random_walk = 2.0e-5;      ///< [rad/s^2/sqrt(Hz)]
  double accel_random_walk = 6.0e-4;     ///< [m/s^3/sqrt(Hz)]
  /// "" when valid, else "<owner>.<field> = <value>: must be <constraint>".
  [[nodiscard]] std::string validate(std::string_view owner = "preintegration") const;
};

/// A navigation state: attitude (world <- body), velocity and position in
/// the world, gyro and accelerometer biases.
struct NavState {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d bg = Eigen::Vector3d::Zero();
  Eigen::Vector3d ba = Eigen::Vector3d::Zero();
};

using Matrix9d = Eigen::Matrix<double, 9, 9>;
using Vector9d = Eigen::Matrix<double, 9, 1>;
/// Residual Jacobian with respect to one state's error
/// [dphi (R Exp(dphi)), dv, dp, dbg, dba] (v, p, biases additive, world).
using Matrix9x15d = Eigen::Matrix<double, 9, 15>;

/// The residual of Forster eq. 45 with its Jacobians.
struct PreintegrationResidual {
  Vector9d r = Vector9d::Zero();  ///< [r_R, r_v, r_p]
  Matrix9x15d J_i = Matrix9x15d::Zero();
  Matrix9x15d J_j = Matrix9x15d::Zero();  ///< zero bias columns: biases of i are used
};

class ImuPreintegration {
 public:
  /// Starts an empty integration with the bias estimates `gyro_bias` and
  /// `accel_bias` (the linearisation point of the bias Jacobians).
  ImuPreintegration(const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& accel_bias,
                    const PreintegrationNoise& noise = {});

  /// The samples between t0 and t1: every step between consecutive finite,
  /// ordered samples inside [t0, t1] uses their mean, with the rates held
  /// before the first and after the last one (as integrate_rotation).
  /// Throws Error when t1 < t0 or no sample is usable.
  static ImuPreintegration between(std::span<const ImuSample> samples, double t0, double t1,
                                   const Eigen::Vector3d& gyro_bias,
                                   const Eigen::Vector3d& accel_bias,
                                   const PreintegrationNoise& noise = {});

  /// One step of `dt` seconds with the measurements held constant over it.
  void integrate(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel, double dt);

  [[nodiscard]] double dt() const { return dt_; }
  [[nodiscard]] const Eigen::Matrix3d& delta_R() const { return dR_; }
  [[nodiscard]] const Eigen::Vector3d& delta_v() const { return dv_; }
  [[nodiscard]] const Eigen::Vector3d& delta_p() const { return dp_; }
  /// Covariance of [dphi, dv, dp] from the white measurement noise
  /// (discrete sigma = density / sqrt(dt) per step).
  [[nodiscard]] const Matrix9d& covariance() const { return cov_; }
  [[nodiscard]] const Eigen::Vector3d& gyro_bias() const { return bg_; }
  [[nodiscard]] const Eigen::Vector3d& accel_bias() const { return ba_; }
  [[nodiscard]] const Eigen::Matrix3d& dR_dbg() const { return dR_dbg_; }
  [[nodiscard]] const Eigen::Matrix3d& dv_dbg() const { return dv_dbg_; }
  [[nodiscard]] const Eigen::Matrix3d& dv_dba() const { return dv_dba_; }
  [[nodiscard]] const Eigen::Matrix3d& dp_dbg() const { return dp_dbg_; }
  [[nodiscard]] const Eigen::Matrix3d& dp_dba() const { return dp_dba_; }

  /// The deltas for other biases to first order (Forster eq. 44):
  /// Delta R Exp(dR_dbg dbg), Delta v + dv_dbg dbg + dv_dba dba, same for p.
  [[nodiscard]] Eigen::Matrix3d corrected_R(const Eigen::Vector3d& gyro_bias) const;
  [[nodiscard]] Eigen::Vector3d corrected_v(const Eigen::Vector3d& gyro_bias,
                                            const Eigen::Vector3d& accel_bias) const;
  [[nodiscard]] Eigen::Vector3d corrected_p(const Eigen::Vector3d& gyro_bias,
                                            const Eigen::Vector3d& accel_bias) const;

  /// Residual between states i (start) and j (end), with the biases of i
  /// (Forster eq. 45): r_R = Log(corrected_R(bg_i)^T R_i^T R_j),
  /// r_v = R_i^T (v_j - v_i - g dt) - corrected_v, r_p likewise.
  [[nodiscard]] PreintegrationResidual residual(const NavState& i, const NavState& j,
                                                const Eigen::Vector3d& gravity) const;

  /// Covariance of the bias random walk over dt(): diag(sigma_g^2, sigma_a^2) dt.
  [[nodiscard]] Eigen::Matrix<double, 6, 6> bias_walk_covariance() const;

 private:
  PreintegrationNoise noise_;
  Eigen::Vector3d bg_, ba_;
  double dt_ = 0;
  Eigen::Matrix3d dR_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d dv_ = Eigen::Vector3d::Zero(), dp_ = Eigen::Vector3d::Zero();
  Matrix9d cov_ = Matrix9d::Zero();
  Eigen::Matrix3d dR_dbg_ = Eigen::Matrix3d::Zero(), dv_dbg_ = Eigen::Matrix3d::Zero(),
                  dv_dba_ = Eigen::Matrix3d::Zero(), dp_dbg_ = Eigen::Matrix3d::Zero(),
                  dp_dba_ = Eigen::Matrix3d::Zero();
};

}  // namespace aploop::vo
