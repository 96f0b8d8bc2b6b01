#include "aploop/exec/snapshot.hpp"

#include <cmath>

#include "aploop/exec/observe_cloud.hpp"
#include "aploop/sim/rgbd_camera.hpp"
#include "aploop/sim/tabletop_views.hpp"

namespace aploop::exec {
namespace {

sim::Primitive capsule_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) {
  sim::Primitive p;
  p.type = sim::PrimitiveType::kCapsule;
  p.radius = r;
  p.length = std::max((b - a).norm(), 1e-3);
  p.T_parent_part = Eigen::Isometry3d::Identity();
  p.T_parent_part.translation() = 0.5 * (a + b);
  const Eigen::Vector3d axis =
      (b - a).norm() > 1e-9 ? Eigen::Vector3d((b - a).normalized()) : Eigen::Vector3d::UnitZ();
  p.T_parent_part.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  return p;
}

sim::Primitive box(const Eigen::Vector3d& size, const Eigen::Isometry3d& T) {
  sim::Primitive p;
  p.type = sim::PrimitiveType::kBox;
  p.size = size;
  p.T_parent_part = T;
  return p;
}

}  // namespace

sim::TabletopObject robot_object(const PhysicsWorld& world) {
  // A capsule per link between consecutive joint frames, the palm
  // and the fingers as boxes at the hand pose.
  const Eigen::Isometry3d T_world_base = world.options().T_world_base;
  const auto frames = world.arm().frames(world.arm_q());
  sim::TabletopObject robot;
  robot.name = "robot";
  robot.kind = "robot";
  robot.shape.type = sim::ShapeType::kCompound;
  const Eigen::Vector3d base = T_world_base.translation();
  robot.shape.parts.push_back(
      capsule_between(base, base + T_world_base.linear() * Eigen::Vector3d(0, 0, 0.1), 0.08));
  for (std::size_t i = 0; i + 1 < frames.size(); ++i) {
    const Eigen::Vector3d a = T_world_base * frames[i].translation();
    const Eigen::Vector3d b = T_world_base * frames[i + 1].translation();
    if ((b - a).norm() > 1e-6) robot.shape.parts.push_back(capsule_between(a, b, 0.06));
  }
  const Eigen::Isometry3d T_world_flange = T_world_base * frames.back();
  robot.shape.parts.push_back(
      box({0.06, 0.26, 0.04}, T_world_flange * Eigen::Translation3d(0, 0, 0.02)));
  const double opening = world.gripper_opening();
  for (int side : {+1, -1}) {
    robot.shape.parts.push_back(
        box({0.024, 0.016, 0.12},
            T_world_flange * Eigen::Translation3d(0, side * (opening + 0.008), 0.1)));
  }
  return robot;
}

sim::TabletopWorld snapshot(const PhysicsWorld& world, const sim::TabletopWorld& original) {
  sim::TabletopWorld out = original;
  out.objects.clear();
  for (const auto& o : original.objects) {
    sim::TabletopObject moved = o;
    moved.T_world_object = world.pose(o.name);
    // A cut body keeps only its half; the piece is drawn on its own below.
    const PhysicsBody* b = world.find_body(o.name);
    if (b != nullptr && world.separated(o.name)) moved.shape = tabletop_shape(b->shapes);
    out.objects.push_back(std::move(moved));
  }
  for (const auto& b : world.bodies()) {
    if (b.piece_of.empty() || original.find(b.name) >= 0) continue;
    sim::TabletopObject piece;
    piece.name = b.name;
    const int origin = original.find(b.piece_of);
    piece.kind = origin >= 0 ? original.objects[static_cast<std::size_t>(origin)].kind : "";
    piece.shape = tabletop_shape(b.shapes);
    piece.T_world_object = world.pose(b.name);
    out.objects.push_back(std::move(piece));
  }
  // A content's particles (the sauce), as the spheres they are.
  for (const auto& b : world.bodies()) {
    if (b.content.empty() || b.shapes.empty()) continue;
    sim::TabletopObject particle;
    particle.name = b.name;
    particle.kind = "particle";
    particle.shape.type = sim::ShapeType::kSphere;
    particle.shape.radius = b.shapes.front().size.x();
    particle.T_world_object = Eigen::Isometry3d::Identity();
    particle.T_world_object.translation() = world.pose(b.name).translation();
    out.objects.push_back(std::move(particle));
  }
  out.objects.push_back(robot_object(world));
  return out;
}

cv::Mat picture(const PhysicsWorld& world, const sim::TabletopWorld& original, double scale) {
  const sim::TabletopWorld shot = snapshot(world, original);
  const Eigen::Vector3d centre = sim::scene_centre(original);
  // From the side of the table opposite the arm, raised, as a person
  // watching the robot would stand.
  Eigen::Vector3d away = centre - world.options().T_world_base.translation();
  away.z() = 0.0;
  away = away.norm() > 1e-6 ? Eigen::Vector3d(away.normalized()) : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d eye =
      centre + 1.1 * away + Eigen::Vector3d(0.25 * away.y(), -0.25 * away.x(), 0.7);
  sim::RgbdRenderOptions options;
  options.noise.factor = 0.0;
  options.threads = 1;
  sim::RgbdIntrinsics& k = options.intrinsics;
  k.width = static_cast<int>(std::lround(k.width * scale));
  k.height = static_cast<int>(std::lround(k.height * scale));
  k.fx *= scale;
  k.fy *= scale;
  k.cx = 0.5 * (k.width - 1);
  k.cy = 0.5 * (k.height - 1);
  return sim::render_rgbd(shot, sim::look_at(eye, centre), options, 0).rgb;
}

}  // namespace aploop::exec
