#pragma once
// Initialisation from the first frames (issue 4, step 5): the relative pose
// of two views from bearing vectors with RANSAC (OpenGV, Stewenius five-point
// solver, which works on bearings anywhere on the sphere, as a catadioptric
// camera needs), refined non-linearly on the inliers, then triangulation.
// Monocular: the baseline has unit length; the caller fixes the scale.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

namespace aploop::vo {

struct TwoViewOptions {
  double ransac_threshold_deg = 0.25;  ///< Angular reprojection threshold.
  int ransac_iterations = 200;
  int min_inliers = 40;
  double min_inlier_ratio = 0.5;
  /// Median rotation-compensated parallax needed: too little baseline leaves
  /// the translation direction and the depths undetermined.
  double min_parallax_deg = 2.0;
  /// "" when valid, else "<owner>.<field> = <value>: must be <constraint>".
  [[nodiscard]] std::string validate(std::string_view owner = "two_view") const;
};

struct TwoViewResult {
  bool ok = false;
  std::string failure;
  /// Second camera in the first camera's frame (p_first = T * p_second),
  /// |translation| = 1.
  Eigen::Isometry3d T_first_second = Eigen::Isometry3d::Identity();
  std::vector<char> inlier;
  std::vector<double> depth;  ///< Along the first bearing, baseline units (0 if not inlier).
  double median_parallax_deg = 0;
  int inliers = 0;
};

/// `first[i]` and `second[i]` are unit bearings of the same feature.
TwoViewResult solve_two_view(const std::vector<Eigen::Vector3d>& first,
                             const std::vector<Eigen::Vector3d>& second,
                             const TwoViewOptions& options);

}  // namespace aploop::vo
