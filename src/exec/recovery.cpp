#include "aploop/exec/recovery.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "aploop/exec/inverse_kinematics.hpp"
#include "aploop/exec/primitives.hpp"

namespace aploop::exec {
namespace {

// The body's bounding box centre and half-extent, turned into the world.
void world_box(const PhysicsWorld& world, const PhysicsBody& body, Eigen::Vector3d& center,
               Eigen::Vector3d& half) {
  const BodyExtent e = body_extent(body);
  const Eigen::Isometry3d T = body.fixed ? body.T_world_body : world.pose(body.name);
  center = T * e.center_body;
  half = T.linear().cwiseAbs() * e.half;
}

// A grasp from above needs the hand above the object pointing down; the
// yaw is free (eight tried), as the primitives choose it from the object.
bool reachable_from_above(const PhysicsWorld& world, const Eigen::Vector3d& above) {
  const Eigen::Isometry3d T_base_world = world.options().T_world_base.inverse();
  for (int k = 0; k < 8; ++k) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = (Eigen::AngleAxisd(k * std::numbers::pi / 4, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    T.translation() = above;
    if (solve_ik(world.arm(), T_base_world * T, world.arm_q()).ok()) return true;
  }
  return false;
}

}  // namespace

std::string no_recovery_reason(const PhysicsWorld& world, const std::string& table,
                               const std::vector<std::string>& needed) {
  const PhysicsBody* t = world.find_body(table);
  if (t == nullptr) return "no table '" + table + "' in the world";
  Eigen::Vector3d tc, th;
  world_box(world, *t, tc, th);
  const double table_top = tc.z() + th.z();
  for (const std::string& name : needed) {
    const PhysicsBody* b = world.find_body(name);
    if (b == nullptr || b->fixed) continue;
    Eigen::Vector3d c, h;
    world_box(world, *b, c, h);
    if (c.z() < table_top || std::abs(c.x() - tc.x()) > th.x() ||
        std::abs(c.y() - tc.y()) > th.y()) {
      return "'" + name + "' is off the table";
    }
    if (!reachable_from_above(world, c + Eigen::Vector3d(0, 0, h.z() + 0.12))) {
      return "'" + name + "' is out of the arm's reach";
    }
  }
  return "";
}

}  // namespace aploop::exec
