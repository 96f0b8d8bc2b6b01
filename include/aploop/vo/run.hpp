#pragma once
// Runs EVO over a whole sequence (issue 4, `aploop vo run`): frames through
// Odometry, and with an IMU the EKF (ekf.hpp) that fuses the VO motion with
// gyro and accelerometer into a metric pose. Without an IMU (or with
// use_imu off) the output is the VO trajectory itself, in VO units (scale
// fixed at initialisation). Shared by the CLI and the benchmark programs.

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/camera/camera_model.hpp"
#include "aploop/eval/trajectory.hpp"
#include "aploop/vo/ekf.hpp"
#include "aploop/vo/frame_source.hpp"
#include "aploop/vo/imu_sample.hpp"
#include "aploop/vo/odometry.hpp"
#include "aploop/vo/point_cloud.hpp"
#include "aploop/vo/stage_timer.hpp"
#include "aploop/vo/window_options.hpp"

namespace aploop::vo {

struct RunOptions {
  OdometryOptions odometry;
  EkfOptions ekf;
  /// The back end when fused: the EKF (light, the default) or the keyframe
  /// window (window_options.hpp). The window runs the EKF until its
  /// visual-inertial initialisation succeeds, then takes over.
  Estimator estimator = Estimator::ekf;
  WindowOptions window;
  bool use_imu = true;  ///< Fuse when IMU samples are given.
  /// Predict each frame's rotation from the gyro (tracker and solver start).
  /// Off by default. With the translation-only LK of issue 4 it made the
  /// turning flights worse (square-heading fused drift 4.6 % without, 29.9 %
  /// with). With the rotation-warped LK (issue 14) it helps circle-heading
  /// and the urban canyon but not every square-heading seed
  /// (docs/benchmarks.md, EVO). It keeps tracking through sudden rotations
  /// (OdometryRobustness).
  bool gyro_prior = false;
  /// The EKF starts at rest: roll/pitch (and a first gyro bias) from the IMU
  /// samples of this long a window around the first frame.
  double static_window_s = 0.2;
  /// Initial guess of the VO scale (metres per VO unit) and its log-sigma.
  double initial_scale = 1.0, initial_scale_log_sigma = 1.5;
  /// Log-sigma of the scale taken from the IMU over the first VO motion.
  double first_scale_log_sigma = 0.5;
  /// Called after every frame with (frames done, total if known).
  std::function<void(std::size_t, std::optional<std::size_t>)> progress;
  /// "" when valid, else "<owner>.<field> = <value>: must be <constraint>".
  [[nodiscard]] std::string validate(std::string_view owner = "run") const;
};

struct RunEvent {
  double t = 0;
  std::string text;
};

struct RunResult {
  bool fused = false;
  eval::Trajectory trajectory;     ///< The output: fused (metric) or VO-only (VO units).
  eval::Trajectory vo_trajectory;  ///< The VO poses (VO world, VO units).
  PointCloud cloud;                ///< In the output's frame.
  /// features, flow, motion, depth, ekf, total (+ epf); with the window
  /// also "window" (its cost per frame) and "window_solve" (per keyframe).
  StageTimer timer;
  OdometryCounters counters;
  EkfCounters ekf_counters;
  WindowCounters window_counters;  ///< With Estimator::window.
  std::vector<RunEvent> events;
  std::size_t frames = 0;
  double final_scale = 1.0;  ///< lambda at the end (fused).
};

RunResult run_vo(FrameSource& frames, const camera::CameraModel& camera,
                 const Eigen::Isometry3d& T_body_cam, const std::vector<ImuSample>& imu,
                 const RunOptions& options);

}  // namespace aploop::vo
