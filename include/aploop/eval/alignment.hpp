#pragma once
// Least-squares alignment of point sets: Umeyama 1991 ("Least-squares
// estimation of transformation parameters between two point patterns") in
// SE(3) and Sim(3), and the 4-DoF position + yaw alignment used for
// visual-inertial odometry (gravity fixes roll and pitch).

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace aploop::eval {

enum class Alignment { se3, sim3, posyaw, none };

/// "se3", "sim3", "posyaw", "none"; throws Error otherwise.
Alignment parse_alignment(const std::string& name);
std::string to_string(Alignment alignment);

/// p_dst ~= scale * rotation * p_src + translation.
struct Similarity {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;
  [[nodiscard]] Eigen::Vector3d apply(const Eigen::Vector3d& p) const {
    return scale * rotation * p + translation;
  }
  /// Applies to a pose: rotation composed, translation scaled.
  [[nodiscard]] Eigen::Isometry3d apply(const Eigen::Isometry3d& T) const;
};

using Points = std::vector<Eigen::Vector3d>;

/// Closed-form alignment of `src` onto `dst` (same size, >= 3 points for
/// se3/sim3, >= 2 for posyaw). Throws Error for too few or degenerate points.
Similarity align(const Points& src, const Points& dst, Alignment alignment);

}  // namespace aploop::eval
