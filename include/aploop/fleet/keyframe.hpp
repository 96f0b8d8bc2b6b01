#pragma once
// A keyframe as one robot shares it with the fleet (issue 13, map sharing):
// a plain struct, free of any transport or vision library, so the DDS
// transport can carry it and the merger can run anywhere (a robot or a
// laptop). Everything geometric is in the robot's own odometry frame and
// units (EVO's VO world: monocular scale fixed at initialisation, or metres
// when the EKF fuses an IMU); the merger estimates how that frame sits in
// the fleet's common frame.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace aploop::fleet {

/// A 256-bit binary descriptor (ORB's layout: 32 bytes, compared by Hamming
/// distance).
using Descriptor = std::array<std::uint8_t, 32>;

/// Hamming distance of two descriptors, 0..256.
[[nodiscard]] int hamming(const Descriptor& a, const Descriptor& b);

/// One tracked feature of a keyframe.
struct KeyframeFeature {
  /// Unit bearing in the camera frame (the omnidirectional camera models
  /// unproject to bearings, so no pixel model is needed downstream).
  Eigen::Vector3d bearing = Eigen::Vector3d::UnitX();
  Descriptor descriptor{};
  /// Inverse depth along `bearing` [1 / odometry unit] and its variance;
  /// rho <= 0 means the depth is unknown (the feature can be matched but
  /// carries no 3-D point).
  double rho = 0;
  double rho_variance = 0;
  std::int32_t track_id = -1;  ///< The robot's feature track, -1 if none.

  [[nodiscard]] bool has_depth() const { return rho > 0 && rho_variance > 0; }
  /// The point in the camera frame (requires has_depth()).
  [[nodiscard]] Eigen::Vector3d point_cam() const { return bearing / rho; }
  /// 1-sigma depth along the ray [odometry units], first order: sigma_rho / rho^2.
  [[nodiscard]] double depth_sigma() const;
};

/// A converged point of the robot's local map, in its odometry frame.
struct MapPoint {
  std::int64_t id = -1;  ///< Unique within a session (e.g. the feature track id).
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double sigma = 0;  ///< 1-sigma position uncertainty (along the ray) [odometry units].
};

struct Keyframe {
  std::string robot;          ///< Robot name, unique in the fleet.
  std::uint64_t session = 0;  ///< Changes whenever the robot (its odometry) restarts.
  std::uint64_t id = 0;       ///< Increasing within a session.
  double stamp = 0;           ///< [s], the fleet's common clock.
  Eigen::Isometry3d T_odom_body = Eigen::Isometry3d::Identity();  ///< Odometry frame <- body.
  Eigen::Isometry3d T_body_cam = Eigen::Isometry3d::Identity();   ///< Body <- camera.
  std::vector<KeyframeFeature> features;
  std::vector<MapPoint> map_points;  ///< Local map points, odometry frame.

  [[nodiscard]] Eigen::Isometry3d T_odom_cam() const { return T_odom_body * T_body_cam; }
  /// "" when the keyframe can be used, else one line naming the robot, the
  /// keyframe and the broken field (non-finite pose, bearing not unit,
  /// negative variance, ...). Received data is checked with this before use.
  [[nodiscard]] std::string validate() const;
};

/// Identifies one odometry session of one robot: the unknown the merger
/// estimates a frame for.
struct SessionKey {
  std::string robot;
  std::uint64_t session = 0;
  friend auto operator<=>(const SessionKey&, const SessionKey&) = default;
  [[nodiscard]] std::string str() const;  ///< "<robot>#<session>"
};

}  // namespace aploop::fleet
