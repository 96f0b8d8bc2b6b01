#pragma once
// Movement primitives of the arm in the physics world: the structure-changing
// actions of the planner are sequences of these (docs/exec.md).
//
// Each primitive moves the hand through waypoints: joint-space interpolation
// for free transport, straight Cartesian lines (IK every `cartesian_step`)
// where the hand is near objects (approach, descent, lift, push). It watches
// what it can on the way — the object still in the hand after the lift and
// during transport (slip), no arm link touching an object — and stops at the
// first failure, with the reason. It never claims what it did not check.

#include <Eigen/Core>
#include <string>
#include <string_view>

#include "aploop/exec/physics_world.hpp"

namespace aploop::exec {

struct PrimitiveOptions {
  double approach_height = 0.12;  ///< above the object before descending [m]
  double cartesian_step = 0.01;   ///< IK waypoint spacing on straight lines [m]
  double joint_speed = 1.0;       ///< largest joint speed in transport [rad/s]
  double line_speed = 0.15;       ///< hand speed on straight lines [m/s]
  double push_speed = 0.05;       ///< hand speed while pushing: the object must not run on [m/s]
  double settle_time = 0.3;       ///< after each segment [s]
  double grip_time = 0.5;         ///< to close or open the fingers [s]
  /// Fault injection: the fingers open this fraction of the way through the
  /// transport (a slip); negative = no fault.
  double slip_fraction = -1.0;
  double place_clearance = 0.004;  ///< object bottom above the target surface at release [m]
  double pour_angle = 1.9;         ///< pour: tilt from upright at the end [rad] (~109°)
  /// pour: the mouth above the target's rim when tilted; lower, the last
  /// link's housing (ahead of and below the mouth when tilted) meets the rim
  /// (measured: at 0.10 m it touched scenario 3's bowl) [m]
  double pour_height = 0.15;
  double pour_hold = 1.5;   ///< pour: held tilted so long [s]
  double pour_speed = 0.1;  ///< pour: hand speed while tilting [m/s]
  double cut_speed = 0.03;  ///< cut: blade speed through the object [m/s]
  /// Putting a knife into its holder: blade speed along the slot [m/s].
  double insert_speed = 0.03;
  /// Fault injection, cut: the stroke passes this far beside the cut plane
  /// along the object's axis (a miss when beyond its end) [m].
  double cut_offset = 0.0;
  /// Fault injection, cut: the blade passes through but the object does not
  /// come apart (the "a cut that does not separate").
  bool cut_fails = false;
  std::string validate(std::string_view owner = "primitive") const;
};

enum class PrimitiveStatus {
  done,
  unreachable,     ///< IK found no solution for a waypoint
  grasp_missed,    ///< the fingers closed without holding the object
  slipped,         ///< the object left the hand during lift or transport
  collided,        ///< an arm link, or the hand, touched an object it should not
  missed_contact,  ///< a push meant to end in contact ended without it
  empty,           ///< a pour from a container that holds no content (any more)
};

struct PrimitiveResult {
  PrimitiveStatus status = PrimitiveStatus::done;
  std::string message;    ///< what failed, where ("slipped during transport of 'cube'")
  double duration = 0.0;  ///< simulated time [s]
  /// Pour: the fraction of the content's particles inside the target's inner
  /// shell at the end; negative for the other primitives.
  double content_in_target = -1.0;
  /// Cut: the blade passed through the object's full height and the object
  /// came apart.
  bool separated = false;
  /// Cut: the stroke began (the knife reached the object's cut plane, or
  /// beside it on a miss); false when the primitive stopped before it.
  bool stroked = false;
  [[nodiscard]] bool ok() const { return status == PrimitiveStatus::done; }
};

/// Picks `object` from above (fingers across its narrower horizontal side)
/// and sets it down with its bottom centre at `p_world_place` (a point on the
/// target surface), then opens and retreats upward.
PrimitiveResult pick_and_place(PhysicsWorld& world, std::string_view object,
                               const Eigen::Vector3d& p_world_place,
                               const PrimitiveOptions& options = {});

/// Picks `object` from above like pick_and_place, carries it over
/// `p_world_over` (a point above the target, e.g. the centre of a container's
/// rim), lowers it until its bottom centre is `drop_height` above that point
/// and opens the fingers: the object falls under physics, unguided.
PrimitiveResult drop(PhysicsWorld& world, std::string_view object,
                     const Eigen::Vector3d& p_world_over, double drop_height = 0.03,
                     const PrimitiveOptions& options = {});

/// Pours the content of `container` (an open container whose cavity holds
/// particles) into `target`: grasps it from above, carries it beside and
/// above the target, tilts it to pour_angle about the horizontal axis across
/// the fingers while its mouth moves over the target's rim centre, holds,
/// returns upright and sets it back where it stood. content_in_target says
/// how much ended inside the target's inner shell.
PrimitiveResult pour(PhysicsWorld& world, std::string_view container, std::string_view target,
                     const PrimitiveOptions& options = {});

/// Cuts `object` (built in welded halves, PhysicsBody::split) with the tool
/// `knife`: grasps the knife from above, lifts it out of its support, turns
/// it so the blade lies in the cut plane, and strokes down through the
/// object along the plane while sliding the edge across the object's width.
/// When the blade's edge has reached the object's bottom (within 2 mm) with
/// the blade in the cut plane (within 5 mm), PhysicsWorld::separate() makes
/// the two halves two bodies. The knife then goes back where it was.
PrimitiveResult cut(PhysicsWorld& world, std::string_view object, std::string_view knife,
                    const PrimitiveOptions& options = {});

/// Puts `tool` (a knife) into the slot of `holder` (holder_slot.hpp): grasps
/// it from above by its handle wherever it lies (on the table after a drop),
/// lifts it, turns it so its blade points down along the slot's axis with
/// its wide side along the slot, carries it over the slot, lowers it along
/// the slot's axis (guarded: a blade blocked on the holder's top is lifted,
/// re-aligned from where it sits in the fingers and tried again), lets go once
/// the blade is inside the slot and backs away along the fingers. Throws
/// Error when the holder has no slot the tool's blade fits.
PrimitiveResult insert_into_holder(PhysicsWorld& world, std::string_view tool,
                                   std::string_view holder, const PrimitiveOptions& options = {});

/// Pushes `object` horizontally along `direction` by `distance` with the
/// closed fingers against its side, then retreats. With `until` naming
/// another object, the push stops as soon as the two touch (push together),
/// and not touching within `distance` is a failure.
PrimitiveResult push(PhysicsWorld& world, std::string_view object, const Eigen::Vector3d& direction,
                     double distance, const PrimitiveOptions& options = {},
                     std::string_view until = {});

/// The body (other than `object`) in the way of the open fingers where
/// push() would put them down behind `object` to push it along
/// `direction` (its box within 3 mm of the fork's, seen in the world's
/// axes), or "" when the place is free. A cucumber lying across the cutting
/// board's edge has the board there: the fork would come down on it.
std::string push_blocked_by(const PhysicsWorld& world, std::string_view object,
                            const Eigen::Vector3d& direction);

/// After a primitive that stopped part-way: opens the fingers and moves the
/// hand straight up by approach_height, ignoring what it and the arm touch
/// as they leave (the next primitive would otherwise start in contact).
PrimitiveResult back_off(PhysicsWorld& world, const PrimitiveOptions& options = {});

/// Moves the arm back to its rest posture above the base.
PrimitiveResult retreat_home(PhysicsWorld& world, const PrimitiveOptions& options = {});

/// Moves the arm to its start posture (every joint at 0: straight up above
/// its base), out of the view of a camera across the table; the cloud mode
/// does this before it looks (ExecuteOptions::clear_view).
PrimitiveResult stand_up(PhysicsWorld& world, const PrimitiveOptions& options = {});

std::string_view to_string(PrimitiveStatus status);

/// Half-extents of a body's axis-aligned bounding box in its own frame, and
/// the box's centre (both from its shapes).
struct BodyExtent {
  Eigen::Vector3d center_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
};
BodyExtent body_extent(const PhysicsBody& body);

}  // namespace aploop::exec
