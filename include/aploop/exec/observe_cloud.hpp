#pragma once
// Perception in the loop, `cloud` mode: what a real robot's RGB-D camera
// would tell the loop (issue 11, "Perception in the loop"). The physics
// world's current state is turned back into the tabletop world description
// (sim's aploop.tabletop/1, the reverse of world_builder's physics_bodies()),
// rendered from the thesis's viewpoint with sim's Xtion-like RGB-D camera and
// its depth noise, and the cloud goes through the geometry module's SEM
// extraction, the path `aploop perceive` takes (labelled objects, RANSAC
// table, touching within tau(z), supports by the resting rule). The result
// is an Observation in the form observe_contacts() gives, so monitoring and
// re-planning do not know which mode they are fed by.
//
//  - The arm and hand are drawn (capsules along the links, boxes for the
//    palm and fingers, as in the keyframe pictures) so that they occlude
//    what is behind them, and their pixels are then removed from the cloud
//    as a robot's self-filter does with its known kinematics: the planner's
//    scenes have no hand, and a hand seen as an object would be one the
//    prior does not know.
//  - A content's particles (the sauce) still inside the container they
//    started in are drawn as part of that container (an opaque bottle hides
//    its sauce; the tabletop shell is open at the top only because it is
//    built from primitives); elsewhere, the largest blob of them is one
//    object under the content's name, stray drops are nothing known.
//  - An object with fewer than `min_object_points` visible points is not
//    seen (absent, as the SEM's prior rule makes it); points more than
//    `fallen_depth` below the table top are cropped away (off the table),
//    as a tabletop pipeline crops to the table's volume.
//  - The camera stays where it was at the first look (a mounted sensor),
//    placed by sim::front_views() with one view and no jitter: 0.8 m in
//    front of the objects' centre, 0.5 m above the table, as the thesis's
//    recordings.
//  - `unsupported`, `held`, `contacts` and `arm_collisions` stay empty: a
//    camera cannot tell an object held by a masked hand from one whose
//    bottom is hidden; the resting rule gives every seen object a support.
//    The loop's settle wait and its two agreeing looks guard against motion.

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/exec/observe.hpp"
#include "aploop/exec/physics_world.hpp"
#include "aploop/sec/scene.hpp"
#include "aploop/sim/rgbd_camera.hpp"
#include "aploop/sim/tabletop_views.hpp"
#include "aploop/sim/tabletop_world.hpp"

namespace aploop::exec {

struct CloudObserveOptions {
  sim::RgbdRenderOptions render;  ///< Xtion intrinsics and depth noise (factor 1)
  sim::ViewOptions view = [] {
    sim::ViewOptions v;
    v.count = 1;
    v.jitter = 0.0;
    v.aim_jitter = 0.0;
    v.azimuth_jitter_deg = 0.0;
    return v;
  }();
  float voxel_size = 0.005f;  ///< geometry's common resolution [m]
  /// Multiplier of the SEM's noise band (geometry::SemOptions::noise_scale);
  /// negative: the render's noise factor.
  double sem_noise_scale = -1.0;
  std::size_t min_object_points = 20;  ///< fewer visible points: not seen
  double fallen_depth = 0.05;          ///< points below the table top by more: cropped [m]
  bool draw_robot = true;              ///< draw the arm (it occludes), then mask it out
  std::string validate(std::string_view owner = "cloud") const;
};

/// The physics world as a tabletop world description, in the tabletop frame
/// (table top z = 0, the table centred on the origin). Bodies become compound
/// objects of their current shapes (a cut body its kept half, its piece an
/// object of its own); kinds come from `reference` (a piece: its origin's).
struct TabletopState {
  sim::TabletopWorld world;
  /// Per render label (0 nothing, 1 the table, i + 2 object i): the name
  /// perception sees it as; "" for nothing it knows (the robot, a stray drop
  /// of a content).
  std::vector<std::string> label_names;
  /// Per render label: removed from the cloud (the robot's self-filter).
  std::vector<bool> masked;
  /// T_tabletop_world: the physics world's frame into the tabletop frame.
  Eigen::Isometry3d T_tabletop_world = Eigen::Isometry3d::Identity();
};

/// A body's shapes (exec's MuJoCo half sizes, body frame) as one compound
/// tabletop shape (full extents): the reverse of physics_bodies()' mapping.
sim::Shape tabletop_shape(const std::vector<Shape>& shapes);

/// The reverse of physics_bodies(): `reference` names the table (its global
/// support, a fixed box body) and gives the kinds and the contents'
/// containers; with `robot`, the arm is added as a compound object.
TabletopState tabletop_state(const PhysicsWorld& world, const sec::Scene& reference, bool robot);

/// What one look took, for the benchmark's time per observation.
struct CloudLookStats {
  int looks = 0;
  double render_seconds = 0.0;    ///< ray casting the RGB-D frame
  double perceive_seconds = 0.0;  ///< cloud -> geometry observation -> SEM
};

/// The cloud-mode observer: a fixed camera, deterministic depth noise per
/// look (seed + look number). Plug it into ExecuteOptions::observer with
/// cloud_observer().
class CloudObserver {
 public:
  explicit CloudObserver(CloudObserveOptions options = {}, std::uint64_t seed = 1);

  /// Renders the world now and returns the observed scene with the objects,
  /// ids and kinds of `reference` (as observe_contacts()); the first call
  /// fixes the camera.
  Observation observe(const PhysicsWorld& world, const sec::Scene& reference);

  /// T_world_camera of the fixed camera in the physics world's frame (empty
  /// before the first look).
  [[nodiscard]] const std::optional<Eigen::Isometry3d>& camera() const { return camera_; }
  [[nodiscard]] const CloudLookStats& stats() const { return stats_; }
  /// What the camera saw at the last look (BGR), the self-filtered robot
  /// pixels and those without depth darkened: the loop's own view.
  [[nodiscard]] const cv::Mat& last_view() const { return last_view_; }
  [[nodiscard]] const CloudObserveOptions& options() const { return options_; }

 private:
  CloudObserveOptions options_;
  std::uint64_t seed_;
  std::optional<Eigen::Isometry3d> camera_;
  CloudLookStats stats_;
  cv::Mat last_view_;
};

/// An ExecuteOptions::observer that looks through `observer` (shared: the
/// executor copies its options for every step, the camera and the look
/// count must stay one).
std::function<Observation(const PhysicsWorld&, const sec::Scene&)> cloud_observer(
    std::shared_ptr<CloudObserver> observer);

/// One look from `T_world_camera` (physics frame) with noise seed `seed`: the
/// stateless core of CloudObserver::observe().
Observation observe_cloud(const PhysicsWorld& world, const sec::Scene& reference,
                          const Eigen::Isometry3d& T_world_camera,
                          const CloudObserveOptions& options, std::uint64_t seed,
                          CloudLookStats* stats = nullptr, cv::Mat* view = nullptr);

/// The camera CloudObserver fixes at its first look: sim::front_views() of
/// the world's tabletop state, in the physics frame.
Eigen::Isometry3d cloud_camera(const PhysicsWorld& world, const sec::Scene& reference,
                               const CloudObserveOptions& options);

}  // namespace aploop::exec
