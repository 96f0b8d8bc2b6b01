#pragma once
// A similarity transform x -> s R x + t between two robots' odometry frames.
// Monocular odometry fixes its scale arbitrarily at initialisation, so two
// robots' frames differ by a scale as well as a rigid motion (Sim(3)).

#include <Eigen/Geometry>

namespace aploop::fleet {

struct Sim3 {
  double scale = 1.0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();

  [[nodiscard]] Eigen::Vector3d operator*(const Eigen::Vector3d& p) const {
    return scale * (R * p) + t;
  }
  /// (this * other)(x) = this(other(x)).
  [[nodiscard]] Sim3 operator*(const Sim3& other) const {
    return {scale * other.scale, R * other.R, scale * (R * other.t) + t};
  }
  [[nodiscard]] Sim3 inverse() const {
    const Eigen::Matrix3d Rt = R.transpose();
    return {1.0 / scale, Rt, -(Rt * t) / scale};
  }
  /// A pose x_a <- x_b mapped by this similarity: rotation composed, the
  /// position transformed (the result is a rigid pose in this frame's units).
  [[nodiscard]] Eigen::Isometry3d apply(const Eigen::Isometry3d& T) const {
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.linear() = R * T.linear();
    out.translation() = (*this) * Eigen::Vector3d(T.translation());
    return out;
  }
  /// From Eigen::umeyama's 4x4 homogeneous result.
  [[nodiscard]] static Sim3 from_matrix(const Eigen::Matrix4d& M);
  [[nodiscard]] bool finite() const;
};

/// How far apart two similarities are: the rotation angle of R_a^T R_b [rad],
/// |log(s_b / s_a)|, and the distance of their translations.
struct Sim3Difference {
  double rotation_rad = 0, log_scale = 0, translation = 0;
};
[[nodiscard]] Sim3Difference difference(const Sim3& a, const Sim3& b);

}  // namespace aploop::fleet
