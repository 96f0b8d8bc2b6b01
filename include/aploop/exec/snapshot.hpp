#pragma once
// Pictures of the physics world with the project's own renderer (sim's
// ray-cast RGB-D camera): the tabletop world with every object at its
// simulated pose, and the arm drawn as capsules along its links and boxes for
// its hand (the robot is not part of the world description).

#include <opencv2/core/mat.hpp>

#include "aploop/exec/physics_world.hpp"
#include "aploop/sim/tabletop_world.hpp"

namespace aploop::exec {

/// The arm as the pictures draw it, in the physics world's frame: a capsule
/// along each link, boxes for the palm and the fingers at their opening;
/// a compound object named "robot" (kind "robot").
sim::TabletopObject robot_object(const PhysicsWorld& world);

/// `original` with the objects moved to where the simulator has them (a cut
/// body as its remaining half, the piece cut off it as an object of its own,
/// a content's particles as spheres) plus the arm as a compound object named
/// "robot".
sim::TabletopWorld snapshot(const PhysicsWorld& world, const sim::TabletopWorld& original);

/// An RGB picture (BGR, 640×480 times `scale`) of the snapshot, noise-free,
/// from the front of the table opposite the arm, looking at the scene's
/// centre.
cv::Mat picture(const PhysicsWorld& world, const sim::TabletopWorld& original, double scale = 1.0);

}  // namespace aploop::exec
