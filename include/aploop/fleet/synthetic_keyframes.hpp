#pragma once
// Synthetic keyframes from a sim world's geometry (issue 13), for the merge
// tests and the many-run benchmark, where rendering and running EVO per
// robot would be too slow. What is real: the scene (sim::Scene, the same
// office and indoor worlds the renderer draws), visibility by ray casting,
// an omnidirectional field of view, inverse-depth noise with its variance,
// monocular frames that differ by an unknown Sim(3). What is modelled:
// landmarks are points where rays from the paths hit the scene, each with a
// random 256-bit descriptor that every view perturbs by flipping
// `flipped_bits` bits (ORB across moderate viewpoint change; see
// docs/fleet.md for the distances measured on rendered frames), plus
// clutter features with random descriptors.
// Similar-looking rooms (distractors): during an alias interval a robot sees
// what it would see from another place (T_seen_true), while its odometry
// keeps its true path, so its view matches that other place exactly in
// appearance and 3-D structure: the hardest kind of wrong match.

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/fleet/keyframe.hpp"
#include "aploop/fleet/sim3.hpp"
#include "aploop/sim/flight_trajectory.hpp"
#include "aploop/sim/scene.hpp"

namespace aploop::fleet {

struct Landmarks {
  std::vector<Eigen::Vector3d> positions;  ///< World frame [m].
  std::vector<Descriptor> descriptors;
  /// How strongly a detector responds to the landmark, uniform in [0, 1]: a
  /// view keeps its most salient visible landmarks, so the same landmarks
  /// are detected again from nearby views, as corners are.
  std::vector<float> saliency;
};

/// Casts `rays_per_viewpoint` random rays from each viewpoint into `scene`;
/// every hit within `max_range` becomes a landmark with a random descriptor.
[[nodiscard]] Landmarks sample_landmarks(const sim::Scene& scene,
                                         const std::vector<Eigen::Vector3d>& viewpoints,
                                         int rays_per_viewpoint, double max_range, unsigned seed);

struct SyntheticCameraOptions {
  double max_range = 6.0;                                  ///< [m]
  double min_elevation_deg = -55, max_elevation_deg = 35;  ///< Omnidirectional band.
  int max_features = 250;            ///< Visible landmarks kept per keyframe (random subset).
  double clutter_fraction = 0.2;     ///< Extra features with random descriptors and depths.
  double bearing_sigma = 0.003;      ///< [rad]
  double rho_relative_sigma = 0.04;  ///< sigma(rho) / rho.
  int flipped_bits = 24;             ///< Descriptor bits flipped per observation.
  [[nodiscard]] std::string validate(std::string_view owner = "camera") const;
};

/// The robot sees from T_seen_true * T_world_body during [from, to].
struct SyntheticAlias {
  double from = 0, to = 0;
  Eigen::Isometry3d T_seen_true = Eigen::Isometry3d::Identity();
  /// Half the features from the true view, half from the alias (a room
  /// whose two halves look alike, e.g. point-symmetric) instead of the alias
  /// replacing the view.
  bool in_addition = false;
};

struct SyntheticRobot {
  std::string robot;
  std::uint64_t session = 0;
  std::vector<std::pair<double, Eigen::Isometry3d>> keyframes;  ///< (stamp, T_world_body).
  /// The truth: where the robot's odometry frame lies in the world
  /// (x_world = T_world_odom * x_odom); its scale is metres per odometry unit.
  Sim3 T_world_odom;
  std::vector<SyntheticAlias> aliases;
};

/// Keyframe poses along a designed path (position and yaw, body level):
/// sampled every `dt` over [t0, t1], a new keyframe whenever the body moved
/// `min_distance` [m] or turned `min_rotation_deg` since the last one (the
/// same rule as the EVO keyframe producer).
[[nodiscard]] std::vector<std::pair<double, Eigen::Isometry3d>> keyframe_poses(
    const sim::PathDesign& path, double t0, double t1, double dt, double min_distance,
    double min_rotation_deg);

/// Map point ids of features seen through an alias carry this offset, so a
/// benchmark can tell them from true observations.
inline constexpr std::int64_t kAliasIdOffset = 1'000'000'000;

[[nodiscard]] std::vector<Keyframe> synthetic_keyframes(const sim::Scene& scene,
                                                        const Landmarks& landmarks,
                                                        const SyntheticRobot& robot,
                                                        const SyntheticCameraOptions& options,
                                                        unsigned seed);

}  // namespace aploop::fleet
