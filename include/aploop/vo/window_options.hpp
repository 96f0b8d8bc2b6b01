#pragma once
// Options of EVO's keyframe window estimator (issue 14, `--estimator
// window`): keyframes chosen by parallax and track loss, a window of the
// last N keyframes (pose, velocity, biases, the inverse depths of their
// features) solved with the bearing residuals and the preintegrated IMU
// between keyframes, the oldest keyframe marginalised into a linear prior.
// The window starts metric from the visual-inertial initialisation
// (vi_initialisation.hpp). See docs/vo.md, "The keyframe window".

#include <Eigen/Geometry>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/vo/imu_preintegration.hpp"
#include "aploop/vo/vi_initialisation.hpp"

namespace aploop::vo {

/// Which back end fuses the VO with the IMU.
enum class Estimator {
  ekf,     ///< The light EKF of issue 4 (ekf.hpp): one VO motion per frame.
  window,  ///< The keyframe window (this file).
};

/// "ekf" / "window".
std::string_view to_string(Estimator e);

struct WindowOptions {
  int size = 8;  ///< N: keyframes kept in the window (after a marginalisation).
  /// A new keyframe when the median rotation-compensated angle between a
  /// feature's bearing at the last keyframe and now exceeds this [deg] ...
  double min_parallax_deg = 1.0;
  /// ... or when fewer than this fraction of the last keyframe's features
  /// are still tracked ...
  double min_tracked_fraction = 0.7;
  /// ... or when this long has passed [s] (keeps the preintegration short).
  double max_interval_s = 0.25;
  double min_interval_s = 0.08;  ///< Never two keyframes closer than this [s].
  /// Bearing noise [rad] of the visual residual (about 1 px on cata480).
  double bearing_sigma_rad = 0.006;
  double huber_sigmas = 2.0;    ///< Huber loss threshold, in sigmas.
  double outlier_sigmas = 6.0;  ///< Observations further off after a solve are dropped.
  /// A feature whose anchor keyframe is marginalised: true (default)
  /// re-anchors it at the next keyframe that saw it and keeps those
  /// observations (VINS-Mono's depth shift, which counts them twice: they
  /// are in the prior too); false starts it again at the next new keyframe,
  /// which loses every link between its observations before and after
  /// (0.9 sigma off the full problem after one keyframe on the synthetic
  /// street, KeyframeWindowMarginalisation). On by default since session 3
  /// of issue 14: urban canyon 11.7 / 12.4 -> 4.5 / 6.1 %, indoor 1.35 ->
  /// 0.85 %, office 1.24 -> 1.27 % (seed 1; urban 1 and 2), at 3-4x the
  /// solve time (docs/benchmarks.md, EVO).
  bool reanchor_on_used_observations = true;
  /// A feature whose anchor keyframe is marginalised while the newest
  /// keyframe still tracks it: true moves its anchor to the next keyframe
  /// that saw it (its depth stays a state, its later observations stay
  /// residuals, only the old anchor's view is dropped); false (default)
  /// marginalises its depth and starts it again, which loses the links
  /// between its observations before and after. Off: on urban canyon seed 2
  /// the along-track error swung by +-15 m with it (docs/benchmarks.md).
  bool hand_over_anchors = false;
  /// Diagnosis (issue 14, the scale shrink): false replaces the
  /// marginalisation prior by holding the oldest kept keyframe fixed.
  bool marginalisation_prior = true;
  /// First-estimate Jacobians: every residual on a keyframe that is in the
  /// marginalisation prior takes its Jacobians at the state the keyframe had
  /// when it entered the prior, as the prior does (first_estimate_cost.hpp).
  /// On a solved synthetic window this keeps the full problem's solution
  /// (0.01 sigma, against 0.27 re-linearised). Off by default: EVO's
  /// keyframes still move 0.4-2.5 m after their first solve, and Jacobians
  /// frozen there made urban canyon seed 2 drift 24.5 % instead of 13.5 %.
  bool first_estimate_jacobians = false;
  int iterations = 6;  ///< Levenberg-Marquardt iterations per solve.
  /// Levenberg-Marquardt's first trust region radius (the inverse of its
  /// first damping) in every solve. Ceres's default, 1e4, damps each step by
  /// 1e-4 times the Hessian's diagonal: along the scale, the window's
  /// weakest direction (a joint move of every position, velocity and depth),
  /// that damping outweighs the accelerometer's information, so 6 iterations
  /// left the scale where the guesses put it (the VO's, at the last scale):
  /// the scale shrink of issue 14. 1e10 starts near Gauss-Newton; a step
  /// that fails still shrinks the region.
  double initial_trust_region = 1e10;
  /// Visual-inertial initialisation: tried at every keyframe once this many
  /// keyframes span at least init_min_s seconds.
  int init_keyframes = 5;
  double init_min_s = 2.0;
  /// ... and when the scales of the last init_agreement_attempts attempts
  /// (consecutive keyframes) all lie within this fraction of the newest (a
  /// linear solve over a short, weakly excited stretch can be tens of
  /// percent off). Two attempts were not enough: on urban canyon seed 2 each
  /// new keyframe raised the scale 4-5 %, so every pair "agreed" while the
  /// scale was still 33 % low; over three, a steady rise must stay below
  /// half the band.
  double init_agreement = 0.05;
  int init_agreement_attempts = 3;
  /// Accepted when the free gravity magnitude of the linear solve is within
  /// this of ViInitOptions::gravity [m/s^2] (a check that scale and gravity
  /// were observable).
  double init_gravity_tolerance = 1.0;
  /// ... and, when > 0, when an accelerometer bias of accel_bias_sigma
  /// (which the linear solve takes as zero) would move its scale by less
  /// than this fraction: at near-constant speed the scale is not observable
  /// yet. Off (0) by default: 0.05 helped the urban canyon's worst seed
  /// (13.5 -> 12.6 %) but not its other (4.8 -> 11.7 %), and indoor never
  /// got below 0.086 (docs/benchmarks.md, EVO).
  double init_max_scale_sigma = 0;
  ViInitOptions init;
  /// Priors at the first keyframe: position and yaw pin the four directions
  /// neither camera nor IMU observe; the biases around the initialisation.
  double gauge_sigma = 1e-3;      ///< [m] and [rad]
  double gyro_bias_sigma = 0.01;  ///< [rad/s]
  double accel_bias_sigma = 0.1;  ///< [m/s^2]
  PreintegrationNoise noise;
  /// "" when valid, else "<owner>.<field> = <value>: must be <constraint>".
  [[nodiscard]] std::string validate(std::string_view owner = "window") const;
};

/// Where one keyframe's window update spent its CPU time [ms] (the calling
/// thread's CPU clock, so a loaded machine does not inflate it).
struct WindowSolveProfile {
  double build_ms = 0;        ///< residuals collected, Ceres problem built
  double ceres_ms = 0;        ///< ceres::Solve
  double outliers_ms = 0;     ///< the outlier check after the solve
  double marginalise_ms = 0;  ///< the oldest keyframe marginalised (prior built)
  /// Inside ceres::Solve (Ceres's own wall-clock split of it) [ms].
  double linear_solver_ms = 0, residual_eval_ms = 0, jacobian_eval_ms = 0;
  [[nodiscard]] double total_ms() const {
    return build_ms + ceres_ms + outliers_ms + marginalise_ms;
  }
};

/// One keyframe as the window left it (diagnosis of issue 14: where the
/// drift comes from): its state right after the solve it was added in, and
/// again when it was marginalised (its last estimate), with the solve's
/// figures.
struct WindowKeyframeLog {
  double t = 0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< world <- body, after its first solve
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  Eigen::Vector3d bg = Eigen::Vector3d::Zero(), ba = Eigen::Vector3d::Zero();
  bool marginalised = false;  ///< the three below are set
  Eigen::Matrix3d R_last = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_last = Eigen::Vector3d::Zero(), v_last = Eigen::Vector3d::Zero();
  int tracked = 0;     ///< features the odometry tracked at this keyframe
  int with_depth = 0;  ///< ... of them with a converged depth (a point guess)
  int features = 0;    ///< inverse depths in the solve
  int residuals = 0, iterations = 0, dropped = 0;
  bool converged = false;  ///< Ceres stopped by a tolerance, not the iteration cap
  double initial_cost = 0, final_cost = 0;
  int prior_rank = 0;      ///< rank of the marginalisation prior in the solve (0: none)
  double scale = 0;        ///< metres per VO unit after this keyframe
  WindowSolveProfile cpu;  ///< CPU time of this keyframe's solve and marginalisation
};

/// What the window did along a run.
struct WindowCounters {
  std::size_t keyframes = 0, solves = 0, marginalised = 0, dropped_observations = 0;
  std::size_t init_attempts = 0;
  double init_t = -1;     ///< Stamp of the keyframe the initialisation succeeded at (-1: never).
  double init_scale = 0;  ///< Metres per VO unit found by the initialisation.
  /// The last attempt's scale sensitivity to the accelerometer bias (relative).
  double init_scale_sigma = 0;
  std::vector<WindowKeyframeLog> log;  ///< Every keyframe solved in the window, in order.
};

}  // namespace aploop::vo
