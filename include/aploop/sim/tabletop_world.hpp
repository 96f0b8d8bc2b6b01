#pragma once
// A tabletop world as data (issue 10, "Data"): a table and objects built from
// four convex primitives (box, cylinder, sphere, capsule). The same expanded
// primitives are what the RGB-D renderer ray-casts and what FCL measures for
// the ground truth, so the picture and the truth can never disagree.
//
// Frames. World: z up, the table's top surface is the plane z = 0, the table
// centred on the origin. Each object has a pose T_world_object; its shape is
// given in the object frame with the origin at the centre of the shape's
// bounding box (a sphere of radius r resting on the table has z = r; a box of
// height h has z = h / 2). Compound shapes give their parts in the object
// frame directly.
//
// Shapes (see docs/tabletop.md for the JSON spelling):
//   box {size}                      full extents along x, y, z
//   cylinder {radius, height}       axis z
//   sphere {radius}
//   capsule {radius, length}        axis z; length of the straight part
//                                   (total height length + 2 radius)
//   l_block {size, thickness}       two boxes: a floor of the full x-y extent
//                                   and `thickness` high, and a wall of
//                                   `thickness` along x at the -x end rising to
//                                   the full height
//   shell {radius, height, wall, base, segments}
//                                   an open container (plate, bowl, cup): a
//                                   base disc (cylinder of `base` height) and a
//                                   wall ring of `segments` boxes whose outer
//                                   faces are at `radius` (a regular polygon)
//   compound {parts}                explicit primitives with poses (a knife
//                                   holder, a bottle with a neck, ...)

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace aploop::sim {

enum class PrimitiveType { kBox, kCylinder, kSphere, kCapsule };
enum class ShapeType { kBox, kCylinder, kSphere, kCapsule, kLBlock, kShell, kCompound };

/// "box", "cylinder", ... (the JSON spelling).
const char* primitive_type_name(PrimitiveType t);
const char* shape_type_name(ShapeType t);

/// One convex primitive, centred on its own frame (the cylinder and capsule
/// along its z axis): the unit both the renderer and FCL work on.
struct Primitive {
  PrimitiveType type = PrimitiveType::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box: full extents [m]
  double radius = 0.0;                             ///< cylinder, sphere, capsule [m]
  double length = 0.0;                             ///< cylinder: height; capsule: straight part [m]
  Eigen::Isometry3d T_parent_part = Eigen::Isometry3d::Identity();  ///< object frame (or world)

  /// Radius of a sphere about the part's origin that holds the part.
  [[nodiscard]] double bounding_radius() const;
  /// "<what>: <field> = <value>: must be ..." for non-finite or non-positive
  /// dimensions, a non-orthonormal rotation or a non-finite position; "" if ok.
  [[nodiscard]] std::string validate(const std::string& what) const;
};

/// An object's shape as the world file describes it (kept for writing back).
struct Shape {
  ShapeType type = ShapeType::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box, l_block: full extents [m]
  double radius = 0.0;                             ///< cylinder, sphere, capsule, shell (outer) [m]
  double height = 0.0;                             ///< cylinder, shell [m]
  double length = 0.0;                             ///< capsule: straight part [m]
  double thickness = 0.0;                          ///< l_block: thickness of floor and wall [m]
  double wall = 0.0;                               ///< shell: wall thickness [m]
  double base = 0.0;                               ///< shell: base thickness [m]
  int segments = 24;                               ///< shell: boxes in the wall ring (>= 6)
  std::vector<Primitive> parts;                    ///< compound only: parts in the object frame

  /// The primitives, in the object frame.
  [[nodiscard]] std::vector<Primitive> expand() const;
  /// "" when the parameters are valid, else "<what>.<field> = <v>: must be ...".
  [[nodiscard]] std::string validate(const std::string& what) const;
};

/// What an open container holds (a sauce, grains): the exec module's physics
/// simulates it as `particles` small spheres inside the container. Not drawn
/// and not part of the ground truth (it is hidden in the container).
/// Format aploop.tabletop/2 (the only addition over /1).
struct Content {
  std::string name;             ///< the planner's name for it (scene files)
  std::string kind = "liquid";  ///< category
  int particles = 24;           ///< how many spheres [1, 500]
  double radius = 0.007;        ///< of each sphere [m], in [0.002, 0.03]
};

struct TabletopObject {
  std::string name;  ///< unique in the world; the name scene files use
  std::string kind;  ///< category (e.g. "fruit", "container", "tool")
  Shape shape;
  Eigen::Isometry3d T_world_object = Eigen::Isometry3d::Identity();
  /// Only for a shell (an open container) whose inside holds the particles.
  std::optional<Content> content;

  /// The shape's primitives in the world frame.
  [[nodiscard]] std::vector<Primitive> world_parts() const;
};

/// The table: a thin box whose top is z = 0, centred on the world origin.
struct Table {
  std::string name = "table";
  std::string kind = "support";
  Eigen::Vector3d size{1.2, 0.8, 0.03};  ///< x, y extent and thickness [m]
  [[nodiscard]] Primitive part() const;
};

/// A body of the world: the table (index 0) or an object (index i + 1).
struct Body {
  std::string name, kind;
  std::vector<Primitive> parts;  ///< world frame
};

struct TabletopWorld {
  std::string name;
  std::string comment;
  Table table;
  std::vector<TabletopObject> objects;

  /// Table first, then the objects in order: body index = label - 1 (labels:
  /// 0 nothing, 1 the table, i + 2 object i).
  [[nodiscard]] std::vector<Body> bodies() const;
  /// Index of the object called `name`, or -1.
  [[nodiscard]] int find(const std::string& name) const;
  /// Structural checks (names unique and non-empty, shapes valid, poses
  /// finite); "" when valid, else "<where>: objects[i] '<name>': ...".
  /// Geometric checks (interpenetration) are in tabletop_truth.hpp.
  [[nodiscard]] std::string validate(const std::string& where = "world") const;
};

}  // namespace aploop::sim
