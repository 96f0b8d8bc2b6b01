#pragma once
// Geometric verification of a place match (issue 13): a Sim(3) between two
// robots' odometry frames from matched 3-D points, by RANSAC over minimal
// 3-point samples solved in closed form (Umeyama, PAMI 1991, through
// Eigen::umeyama) and a final refit on the inliers.
// Why Eigen and not OpenGV: OpenGV's point-cloud problem (threept_arun,
// PointCloudSacProblem) estimates a rigid transform only, and monocular
// odometry frames differ by a scale as well; Umeyama with scaling is the
// closed-form Sim(3) solution.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/fleet/sim3.hpp"

namespace aploop::fleet {

/// A matched point seen by two robots: `a` in frame A, `b` in frame B, with
/// their 1-sigma position uncertainties (in their own frame's units, from
/// the inverse-depth variances). The estimate is T_a_b: a ~ T_a_b * b.
struct PointPair {
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
  double sigma_a = 0, sigma_b = 0;
};

struct Sim3RansacOptions {
  int iterations = 300;  ///< Minimal samples drawn.
  /// A pair is an inlier when |a - T b| < chi * sqrt(sigma_a^2 + (s sigma_b)^2 + floor^2).
  double chi = 3.0;
  /// Relative floor of the noise model, times the median depth of the
  /// A points (lateral bearing noise and the odometry's own drift).
  double sigma_floor = 0.01;
  int min_inliers = 15;           ///< Absolute minimum of inliers after the refit.
  double min_inlier_ratio = 0.3;  ///< Inliers / pairs after the refit.
  /// Minimal samples whose triangle is this thin (smallest height / longest
  /// side) are degenerate and skipped.
  double min_sample_spread = 0.1;
  int refits = 3;  ///< Refit on the inliers and re-classify this many times.
  unsigned seed = 1;
  [[nodiscard]] std::string validate(std::string_view owner = "ransac") const;
};

struct Sim3RansacResult {
  bool success = false;
  std::string message;  ///< Why it failed (or "ok").
  Sim3 T_a_b;
  std::vector<int> inliers;  ///< Indices into the pairs.
  double inlier_ratio = 0;
  double rms = 0;  ///< RMS of |a - T b| over the inliers, A units.
  int samples = 0, degenerate_samples = 0;
};

[[nodiscard]] Sim3RansacResult estimate_sim3(const std::vector<PointPair>& pairs,
                                             const Sim3RansacOptions& options);

}  // namespace aploop::fleet
