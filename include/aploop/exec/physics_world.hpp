#pragma once
// The physics world: a table with objects and the seven-joint arm with a
// two-finger gripper, simulated by MuJoCo (headless). MuJoCo stays behind
// this header (pimpl): only physics_world.cpp includes it.
//
// The arm is position-servoed joint by joint, with the gravity and Coriolis
// forces compensated exactly (qfrc_applied = qfrc_bias each step), as the
// LWR's own controller does. Grasps hold by friction between the fingers and
// the object; the optional grasp assist welds a touched object to the hand
// and is reported as such by the caller.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "aploop/exec/arm_kinematics.hpp"
#include "aploop/exec/physics_body.hpp"

namespace aploop::exec {

struct PhysicsOptions {
  double timestep = 0.002;        ///< [s]
  double joint_kp = 2000.0;       ///< servo stiffness [N·m/rad]
  double joint_damping = 15.0;    ///< [N·m·s/rad]
  double finger_force = 40.0;     ///< largest squeeze per finger [N]
  double finger_range = 0.12;     ///< largest opening per finger [m] (0.24 m across: boards)
  double finger_friction = 1.2;   ///< rubber pads
  double contact_margin = 0.004;  ///< pairs closer than this are listed as contacts [m]
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();  ///< arm mount
  std::string validate(std::string_view owner = "physics") const;
};

/// Two bodies in contact (or closer than the margin). "hand" stands for the
/// palm and both fingers.
struct ContactPair {
  std::string a;
  std::string b;
  double distance = 0.0;  ///< signed: < 0 penetrating [m]
  /// Contact normal of the closest contact, pointing from a toward b, in the
  /// world frame: whether b rests on a shows as normal·up > 0.
  Eigen::Vector3d normal_a_b = Eigen::Vector3d::UnitZ();
};

class PhysicsWorld {
 public:
  PhysicsWorld(std::vector<PhysicsBody> bodies, const PhysicsOptions& options = {});
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  /// Advances by `seconds` (rounded to whole time steps).
  void step(double seconds);
  [[nodiscard]] double time() const;

  /// Joint-position servo targets of the arm (clamped to the limits).
  void set_arm_target(const Eigen::VectorXd& q);
  [[nodiscard]] Eigen::VectorXd arm_q() const;
  /// Puts the arm at q at rest, at once (for the start of a run).
  void reset_arm(const Eigen::VectorXd& q);
  /// Opening per finger in [0, finger_range]; 0 squeezes shut.
  void set_gripper(double opening);
  [[nodiscard]] double gripper_opening() const;

  /// Sets a free body's linear velocity (world frame) [m/s]: an external
  /// push. Throws Error for an unknown or fixed body.
  void set_velocity(std::string_view body, const Eigen::Vector3d& v_world);
  /// The fastest free body (objects, pieces; not the arm) and its linear
  /// speed [m/s]; {"", 0} when nothing is free. The loop waits for this to
  /// fall before it looks: an object still rolling is not a scene yet.
  [[nodiscard]] std::pair<std::string, double> fastest_body() const;

  /// T_world_tool of the hand (between the fingertips), from the simulator.
  [[nodiscard]] Eigen::Isometry3d hand_pose() const;
  /// T_world_body of a named body (a half still welded on included); throws
  /// Error for an unknown name.
  [[nodiscard]] Eigen::Isometry3d pose(std::string_view body) const;
  /// Every pair of distinct bodies in contact or within the margin, sorted.
  [[nodiscard]] std::vector<ContactPair> contacts() const;

  /// Calls `on_frame` while stepping, each time another `period` of
  /// simulated time has passed since this call: the frames of an animation
  /// of the run. It sees the world
  /// between two steps and must not step it. An empty function stops it.
  void set_frame_callback(double period, std::function<void(const PhysicsWorld&)> on_frame);

  /// Cuts a body built in halves (PhysicsBody::split): the weld between them
  /// is switched off and the second half becomes the body `split->piece`
  /// (in bodies() from now on, its piece_of naming this one). Returns false
  /// when already cut; throws Error for a body without halves.
  bool separate(std::string_view body);
  /// True once separate(body) has cut it.
  [[nodiscard]] bool separated(std::string_view body) const;

  [[nodiscard]] const ArmKinematics& arm() const;
  [[nodiscard]] const PhysicsOptions& options() const;
  [[nodiscard]] const std::vector<PhysicsBody>& bodies() const;
  /// The body called `name`, or nullptr (callers say what the name was for).
  [[nodiscard]] const PhysicsBody* find_body(std::string_view name) const;
  /// The generated MJCF model, to inspect with MuJoCo's own viewer.
  [[nodiscard]] const std::string& mjcf() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Distance from the flange to the point between the fingertips [m].
inline constexpr double kHandToolLength = 0.16;

}  // namespace aploop::exec
