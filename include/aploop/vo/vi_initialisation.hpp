#pragma once
// Visual-inertial initialisation from up-to-scale VO keyframes and the IMU
// between them, in the loosely coupled form of VINS-Mono (Qin, Li, Shen,
// "VINS-Mono: A Robust and Versatile Monocular Visual-Inertial State
// Estimator", IEEE T-RO 2018, section V) with the preintegration of Forster
// et al. 2017 (imu_preintegration.hpp):
//  1. gyro bias: Gauss-Newton on the rotation residuals
//     Log((Delta R_k Exp(dR_dbg dbg))^T R_k^T R_k+1) over all keyframe pairs;
//  2. velocities, gravity and the metric scale s by linear least squares
//     from s p_k (p_k the VO positions, metric = s * VO units);
//  3. gravity refined on the sphere of its known magnitude (two tangent
//     parameters), re-solving velocities and scale each time.
// The accelerometer bias is taken as zero in these linear steps (as
// VINS-Mono does): over a few seconds it is hard to tell from gravity's
// direction. refine_visual_inertial() then estimates it with everything
// else in the inertial-only maximum a posteriori problem of ORB-SLAM3
// (Campos, Montiel, Tardos, "Inertial-Only Optimization for Visual-Inertial
// Initialization", ICRA 2020): the VO poses fixed up to scale, the
// preintegration residuals weighted by their covariance, priors on the
// biases.

#include <Eigen/Core>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/vo/imu_preintegration.hpp"
#include "aploop/vo/imu_sample.hpp"

namespace aploop::vo {

/// One keyframe's body pose from the VO: attitude (VO world <- body) and
/// position in VO units, at stamp t.
struct ViKeyframe {
  double t = 0;
  Eigen::Matrix3d R_vo_body = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_vo_body = Eigen::Vector3d::Zero();
};

struct ViInitOptions {
  double gravity = 9.81;       ///< Magnitude [m/s^2] the refinement keeps.
  int gyro_iterations = 3;     ///< Gauss-Newton steps for the gyro bias.
  int gravity_iterations = 4;  ///< Tangent-space refinements of gravity.
  /// Smallest accepted ViInitResult::conditioning: below it the motion did
  /// not excite scale and gravity and the solve is refused (the noise-free
  /// test flights give 3e-3 to 9e-3 over 2.4 s).
  double min_conditioning = 1e-6;
  PreintegrationNoise noise;
  /// "" when valid, else "<owner>.<field> = <value>: must be <constraint>".
  [[nodiscard]] std::string validate(std::string_view owner = "vi_init") const;
};

struct ViInitResult {
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  double scale = 0;                                      ///< metric = scale * VO units.
  Eigen::Vector3d gravity_vo = Eigen::Vector3d::Zero();  ///< refined, in the VO world.
  double gravity_unrefined = 0;             ///< |g| of the free linear solve (a check: ~9.81).
  std::vector<Eigen::Vector3d> velocities;  ///< metric, VO world, one per keyframe.
  double rotation_rms = 0;                  ///< RMS rotation residual after the bias solve [rad].
  /// Ratio of the smallest to the largest singular value of the final
  /// (column-scaled) linear system: near 0 when the motion does not excite
  /// scale or gravity (e.g. constant velocity).
  double conditioning = 0;
  /// World (z up, gravity -z) <- VO world, with the VO world's yaw kept.
  Eigen::Matrix3d R_world_vo = Eigen::Matrix3d::Identity();
};

struct ViRefineOptions {
  int iterations = 10;            ///< Gauss-Newton steps.
  double gyro_bias_sigma = 0.01;  ///< Prior around the linear estimate [rad/s].
  double accel_bias_sigma = 0.1;  ///< Prior around zero [m/s^2].
  /// Noise of each VO keyframe position [m] added to the preintegrated
  /// position's covariance (2 sigma^2 per pair: both ends). 0 takes the VO
  /// positions as exact, which lets their errors decide the scale.
  double vo_position_sigma = 0.0;
  /// "" when valid, else "<owner>.<field> = <value>: must be <constraint>".
  [[nodiscard]] std::string validate(std::string_view owner = "vi_refine") const;
};

/// Refinement of initialise_visual_inertial's result: scale, gravity
/// direction (magnitude kept), velocities, gyro and accelerometer biases
/// (one of each for the window) by Gauss-Newton on the covariance-weighted
/// preintegration residuals (imu_preintegration.hpp, analytic Jacobians).
struct ViRefineResult {
  ViInitResult state;  ///< Refined; R_world_vo follows the refined gravity.
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
  double cost_before = 0, cost_after = 0;  ///< Weighted squared residuals.
  /// Standard deviation of the scale from the inverse Gauss-Newton Hessian
  /// of the last step (the IMU noise model's; VO poses taken as exact).
  double scale_sigma = 0;
};

ViRefineResult refine_visual_inertial(std::span<const ViKeyframe> keyframes,
                                      std::span<const ImuSample> imu, const ViInitResult& init,
                                      const ViInitOptions& options = {},
                                      const ViRefineOptions& refine = {});

/// Needs at least 3 keyframes with increasing stamps inside the samples'
/// span and motion that excites the scale (conditioning >=
/// min_conditioning, positive scale); throws Error otherwise. `gyro_bias_guess` starts step 1.
ViInitResult initialise_visual_inertial(
    std::span<const ViKeyframe> keyframes, std::span<const ImuSample> imu,
    const ViInitOptions& options = {},
    const Eigen::Vector3d& gyro_bias_guess = Eigen::Vector3d::Zero());

/// How far an accelerometer bias of `accel_bias_sigma` per axis (which the
/// linear steps take as zero) moves initialise_visual_inertial's scale:
/// sqrt(sum over the body axes of (s(b e_axis) - s)^2) / s, each s(b e_axis)
/// re-solved with every sample's specific force shifted by b along that
/// axis. Near-constant-speed flight leaves the scale and such a bias hard to
/// tell apart (issue 14: a street at 5 m/s gave a scale 33 % low), but on a
/// noise-free flight an x/y bias barely moved the scale while this measure
/// was 4.4 %: an experiment (WindowOptions::init_max_scale_sigma, off by
/// default), not a validated observability test. Infinity when a shifted
/// solve is refused.
double scale_sensitivity_to_accel_bias(std::span<const ViKeyframe> keyframes,
                                       std::span<const ImuSample> imu, double scale,
                                       double accel_bias_sigma, const ViInitOptions& options = {});

}  // namespace aploop::vo
