#pragma once
// What the physics world is built from: rigid bodies made of primitive shapes.
// The tabletop world description (sim) converts to this; the exec module does
// not depend on how a world was written down.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace aploop::exec {

enum class ShapeKind { box, cylinder, sphere, capsule };

/// One primitive of a body, in the body's frame. Sizes as in MuJoCo:
/// box = half-extents (x, y, z); cylinder and capsule = (radius, half-length
/// along z, unused); sphere = (radius, unused, unused).
struct Shape {
  ShapeKind kind = ShapeKind::box;
  Eigen::Vector3d size = Eigen::Vector3d::Constant(0.05);
  Eigen::Isometry3d T_body_shape = Eigen::Isometry3d::Identity();
};

/// The inside of an open container (bowl, cup, bottle), in the body frame: a
/// vertical cylinder about the body's z axis from `bottom` to `top`. A point
/// there is inside the container's inner shell (pour counts its particles).
struct Cavity {
  double radius = 0.0;  ///< inner radius [m]; 0 = the body is no container
  double bottom = 0.0;  ///< the base's upper face [m]
  double top = 0.0;     ///< the rim [m]
  [[nodiscard]] bool valid() const { return radius > 0.0 && top > bottom; }
  [[nodiscard]] bool contains(const Eigen::Vector3d& p_body) const {
    return valid() && p_body.head<2>().norm() < radius && p_body.z() > bottom && p_body.z() < top;
  }
};

/// A body that can be cut (MuJoCo cannot fracture): it is built as two halves
/// held together by a weld constraint; PhysicsWorld::separate() switches the
/// weld off and the second half becomes a body of its own called `piece`.
/// Until then the body keeps its whole shapes for everything that reasons
/// about it (grasps, footprints) and contacts of either half are its own.
struct CutSplit {
  std::string piece;                ///< the second half's name once separate
  std::vector<Shape> kept;          ///< this body's shapes after the cut
  std::vector<Shape> piece_shapes;  ///< the piece's shapes, in this body's frame
  Eigen::Vector3d plane_point = Eigen::Vector3d::Zero();    ///< on the cut plane, body frame
  Eigen::Vector3d plane_normal = Eigen::Vector3d::UnitX();  ///< the cut plane's normal, body frame
  std::vector<std::string> passes;  ///< bodies that pass through it without contact (the knife)
};

/// A rigid body: a free object on the table, or a fixed one (the table).
struct PhysicsBody {
  std::string name;
  std::vector<Shape> shapes;
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  double mass = 0.2;      ///< [kg], of the whole body; ignored when fixed
  double friction = 0.7;  ///< sliding friction coefficient (kitchen objects 0.4–0.9)
  bool fixed = false;     ///< welded to the world (table, holder)
  Eigen::Vector3d rgb = Eigen::Vector3d(0.7, 0.7, 0.7);  ///< for pictures, in [0, 1]
  Cavity cavity;                                         ///< the inside, for containers
  std::optional<CutSplit> split;  ///< two welded halves, for an object to be cut
  /// A particle of a content (the sauce in a bottle): the content's name,
  /// which contacts report for it; "" for an ordinary body.
  std::string content;
  /// A piece cut off another body (set by PhysicsWorld::separate()).
  std::string piece_of;
};

/// Checks names (non-empty, unique, not reserved for the robot: "hand",
/// "finger_left", "finger_right", "link1".."link7", "world") and sizes;
/// returns "" or the first problem, naming the body.
std::string validate_bodies(const std::vector<PhysicsBody>& bodies);

std::string_view to_string(ShapeKind kind);

}  // namespace aploop::exec
