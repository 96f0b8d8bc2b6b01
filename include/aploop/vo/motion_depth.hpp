#pragma once
// Motion and depth estimation (spec vo.md, step 5; issue 4): the 6-DoF
// motion of the current frame plus one inverse depth per feature, N + 6
// unknowns, by robust non-linear least squares (Ceres) on the image-space
// error over the last L frames. Older frame poses are fixed (they were
// solved when they were current), so the problem is a star: every depth
// couples only with the current pose, which Ceres' Schur solver eliminates
// cheaply. The motion covariance is the inverse of the Schur complement of
// the Gauss-Newton Hessian at the solution (depths marginalised).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/camera/camera_model.hpp"

namespace aploop::vo {

struct MotionDepthOptions {
  double sigma_px = 0.7;        ///< Pixel noise of a tracked feature.
  double huber_sigmas = 1.5;    ///< Huber loss threshold in sigmas.
  int max_iterations = 8;       ///< Levenberg-Marquardt iterations.
  int min_features = 12;        ///< Fewer usable features: the solve fails.
  double outlier_px = 3.0;      ///< Final current-frame error above this: outlier.
  bool optimise_depths = true;  ///< false: motion only (depths held).
  /// "" when valid, else "<owner>.<field> = <value>: must be <constraint>".
  [[nodiscard]] std::string validate(std::string_view owner = "motion_depth") const;
};

/// One observation of a feature in a frame of the window.
struct WindowObservation {
  /// The frame's camera pose (world <- camera); nullptr = the current frame.
  const Eigen::Isometry3d* T_world_cam = nullptr;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
};

struct WindowFeature {
  Eigen::Isometry3d T_world_anchor = Eigen::Isometry3d::Identity();  ///< Anchor camera (fixed).
  Eigen::Vector3d anchor_bearing = Eigen::Vector3d::UnitZ();         ///< Unit, anchor camera frame.
  std::vector<WindowObservation> observations;  ///< In the window, anchor excluded.
  double inverse_depth = 1.0;                   ///< Initial value.
};

struct MotionDepthResult {
  bool ok = false;
  std::string failure;                                            ///< Why, when !ok.
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();  ///< Solved current camera.
  /// Covariance of [dt (world); w (right rotation increment)].
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
  std::vector<double> inverse_depth;           ///< Per input feature.
  std::vector<double> inverse_depth_variance;  ///< Marginal, per input feature.
  std::vector<char> inlier;                    ///< Per input feature.
  std::vector<double> current_error_px;        ///< Final error in the current frame.
  int iterations = 0;
  int used_features = 0;
  double initial_rms_px = 0, final_rms_px = 0;
};

/// Solves for the current camera pose starting at `T_world_predicted`. Features without an
/// observation in the current frame are ignored.
MotionDepthResult solve_motion_depth(const camera::CameraModel& camera,
                                     const Eigen::Isometry3d& T_world_predicted,
                                     const std::vector<WindowFeature>& features,
                                     const MotionDepthOptions& options);

}  // namespace aploop::vo
