#pragma once
// The physics world from the one tabletop world description (sim's
// aploop.tabletop/1) that rendering and ground truth use: the same
// primitives, with masses and friction plausible for kitchen objects, and the
// arm mounted at the table's near edge.

#include <string>
#include <vector>

#include "aploop/exec/physics_body.hpp"
#include "aploop/exec/physics_world.hpp"
#include "aploop/sec/scene.hpp"
#include "aploop/sim/tabletop_world.hpp"

namespace aploop::exec {

/// Density [kg/m³] and friction of a kind (liquid 1000 and 0.1, fruit 850 and 0.6, tool 2000 and
/// 0.5, container 900 and 0.6, board 700 and 0.7, holder 800 and 0.7,
/// anything else 600 and 0.6), from the object's kind string; masses are then
/// clamped to [0.02, 1.5] kg (an apple of r = 0.04 m weighs ~0.23 kg).
struct Material {
  double density = 600.0;
  double friction = 0.6;
};
Material material_of(const std::string& kind);

/// Table (fixed) and objects (free), names as in the world. Shells get their
/// cavity (the inner shell); a container's content becomes its particles
/// (content_particles), after the container.
std::vector<PhysicsBody> physics_bodies(const sim::TabletopWorld& world);

/// The particles of a container's content (sim::Content): spheres named
/// "<content>#<k>" on a grid inside the container's inner shell, liquid
/// density 1000 kg/m³ (frictionless in the simulator).
std::vector<PhysicsBody> content_particles(const sim::TabletopObject& container);

/// Builds `object` in two welded halves (PhysicsBody::split), to be cut by
/// `tool`: the cut plane goes through the shape's centre across its longest
/// axis, the halves keep its kind with `gap` between them (closer than the
/// contact margin, so that the two pieces touch once cut), and `tool` passes
/// through both without contact. The object must be one box, cylinder or
/// capsule; Error otherwise.
void make_cuttable(std::vector<PhysicsBody>& bodies, const std::string& object,
                   const std::string& piece, const std::string& tool, double gap = 0.002);

/// The arm's mount: on a point 0.1 m outside the table's edge, at the height
/// of the table top, facing the table's centre; of the points every 5 cm
/// along the edges, the one that puts every object most comfortably between
/// 0.42 and 0.72 m from the base (the LWR's reach down to the table).
Eigen::Isometry3d arm_mount(const sim::TabletopWorld& world);

/// The objects of a world as a planner's scene (ids 0 = table, i + 1 =
/// object i, kinds from the world, the table the global support), every
/// object present and N to all: the reference observe_contacts() fills in.
sec::Scene reference_scene(const sim::TabletopWorld& world);

/// PhysicsOptions with the arm mounted by arm_mount().
PhysicsOptions physics_options(const sim::TabletopWorld& world, PhysicsOptions options = {});

}  // namespace aploop::exec
