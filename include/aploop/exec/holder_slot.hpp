#pragma once
// The slot of a holder (a knife block): the hollow in its top that a blade
// stands in, found from the holder's own shapes, so that a tool can be put
// into it along its axis instead of onto its top (docs/exec.md, "Putting a
// knife into its holder").

#include <Eigen/Geometry>
#include <optional>
#include <string_view>

#include "aploop/exec/physics_body.hpp"
#include "aploop/exec/physics_world.hpp"

namespace aploop::exec {

/// A slot in the world: its frame has its origin on the slot's floor at the
/// middle of its opening, z up along the slot, x along its long side.
struct HolderSlot {
  Eigen::Isometry3d T_world_slot = Eigen::Isometry3d::Identity();
  double half_long = 0.0;    ///< half the opening along x [m]
  double half_narrow = 0.0;  ///< half the opening along y [m]
  double depth = 0.0;        ///< from the floor to the holder's top [m]
};

/// The slot of `body` posed at `T_world_body`: the largest hollow of its top
/// (on a 1 mm height map in the body frame) that is enclosed on every side
/// and at least 2 cm deep; nullopt when it has none (a plate, a box).
std::optional<HolderSlot> find_slot(const PhysicsBody& body, const Eigen::Isometry3d& T_world_body);

/// The slot of the named body where the world has it now.
std::optional<HolderSlot> holder_slot(const PhysicsWorld& world, std::string_view holder);

/// The box shape of `tool` whose cross-section fits into `slot` (a blade),
/// or nullptr.
const Shape* blade_for(const PhysicsBody& tool, const HolderSlot& slot);

/// True when `holder` has a narrow slot (under 2 cm across: not a bowl's
/// inside) that a blade of `tool` fits: putting the tool "on" the holder
/// then means into its slot.
bool fits_into_slot(const PhysicsWorld& world, std::string_view tool, std::string_view holder);

}  // namespace aploop::exec
