#include "aploop/exec/world_builder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "aploop/core/error.hpp"

namespace aploop::exec {
namespace {

constexpr double kTableDepth = 0.2;  // [m]
// Horizontal distances from the LWR's base at which it reaches down to the
// table top with the hand pointing down: nearer, the elbow (A4) would fold
// past its 120°; farther, the arm is stretched near its singularity.
constexpr double kReachInner = 0.42;
constexpr double kReachOuter = 0.72;

bool contains(const std::string& s, const char* word) { return s.find(word) != std::string::npos; }

Shape to_shape(const sim::Primitive& p, const Eigen::Isometry3d& T_body_part) {
  Shape s;
  s.T_body_shape = T_body_part;
  switch (p.type) {
    case sim::PrimitiveType::kBox:
      s.kind = ShapeKind::box;
      s.size = 0.5 * p.size;
      break;
    case sim::PrimitiveType::kCylinder:
      s.kind = ShapeKind::cylinder;
      s.size = Eigen::Vector3d(p.radius, 0.5 * p.length, 0.0);
      break;
    case sim::PrimitiveType::kSphere:
      s.kind = ShapeKind::sphere;
      s.size = Eigen::Vector3d(p.radius, 0.0, 0.0);
      break;
    case sim::PrimitiveType::kCapsule:
      s.kind = ShapeKind::capsule;
      s.size = Eigen::Vector3d(p.radius, 0.5 * p.length, 0.0);
      break;
  }
  return s;
}

double volume(const sim::Primitive& p) {
  constexpr double kPi = std::numbers::pi;
  switch (p.type) {
    case sim::PrimitiveType::kBox:
      return p.size.prod();
    case sim::PrimitiveType::kCylinder:
      return kPi * p.radius * p.radius * p.length;
    case sim::PrimitiveType::kSphere:
      return 4.0 / 3.0 * kPi * std::pow(p.radius, 3);
    case sim::PrimitiveType::kCapsule:
      return kPi * p.radius * p.radius * (p.length + 4.0 / 3.0 * p.radius);
  }
  return 0.0;
}

}  // namespace

Material material_of(const std::string& kind) {
  if (contains(kind, "fruit") || contains(kind, "vegetable")) return {850.0, 0.6};
  if (contains(kind, "tool") || contains(kind, "knife")) return {2000.0, 0.5};
  if (contains(kind, "board")) return {700.0, 0.7};
  if (contains(kind, "holder")) return {800.0, 0.7};
  if (contains(kind, "liquid")) return {1000.0, 0.1};
  if (contains(kind, "container") || contains(kind, "cup") || contains(kind, "bowl") ||
      contains(kind, "plate")) {
    return {900.0, 0.6};
  }
  return {};
}

std::vector<PhysicsBody> physics_bodies(const sim::TabletopWorld& world) {
  std::vector<PhysicsBody> out;
  PhysicsBody table;
  table.name = world.table.name;
  table.fixed = true;
  table.friction = 0.6;
  table.rgb = Eigen::Vector3d(0.55, 0.4, 0.25);
  // The table's collision box is thick (kTableDepth) whatever its drawn
  // thickness: MuJoCo 2.2 collides cylinders with boxes through one
  // general-convex contact point per step, and a rocking cylinder tunnels
  // through a 3 cm slab within a second.
  sim::Primitive top = world.table.part();
  top.size.z() = std::max(top.size.z(), kTableDepth);
  top.T_parent_part.translation().z() = -0.5 * top.size.z();
  table.shapes.push_back(to_shape(top, top.T_parent_part));
  out.push_back(std::move(table));
  for (const auto& object : world.objects) {
    PhysicsBody b;
    b.name = object.name;
    b.T_world_body = object.T_world_object;
    const Material m = material_of(object.kind);
    b.friction = m.friction;
    double v = 0.0;
    for (const auto& part : object.shape.expand()) {
      b.shapes.push_back(to_shape(part, part.T_parent_part));
      v += volume(part);
    }
    b.mass = std::clamp(m.density * v, 0.02, 1.5);
    if (object.shape.type == sim::ShapeType::kShell) {
      // The inner shell: inside the wall ring's inner faces, above the base.
      b.cavity.radius = object.shape.radius - object.shape.wall;
      b.cavity.bottom = -0.5 * object.shape.height + object.shape.base;
      b.cavity.top = 0.5 * object.shape.height;
    }
    out.push_back(std::move(b));
    if (object.content) {
      for (auto& p : content_particles(object)) out.push_back(std::move(p));
    }
  }
  return out;
}

std::vector<PhysicsBody> content_particles(const sim::TabletopObject& container) {
  require(container.content.has_value() && container.shape.type == sim::ShapeType::kShell,
          [&] { return "world: '" + container.name + "' has no content in an open container"; });
  const sim::Content& c = *container.content;
  const sim::Shape& shell = container.shape;
  // A cubic grid of spacing 2.1 r from the base up, inside the inner
  // cylinder: the particles start apart and settle in the first steps.
  const double r = c.radius;
  const double pitch = 2.1 * r;
  const double inner = shell.radius - shell.wall - r;
  const double z0 = -0.5 * shell.height + shell.base + r + 0.0005;
  const double z1 = 0.5 * shell.height - r;
  const Material m = material_of(c.kind);
  std::vector<PhysicsBody> out;
  for (double z = z0; z <= z1 + 1e-12 && static_cast<int>(out.size()) < c.particles; z += pitch) {
    for (double x = -inner; x <= inner + 1e-12; x += pitch) {
      for (double y = -inner; y <= inner + 1e-12; y += pitch) {
        if (x * x + y * y > inner * inner || static_cast<int>(out.size()) >= c.particles) continue;
        PhysicsBody p;
        p.name = c.name + "#" + std::to_string(out.size() + 1);
        p.content = c.name;
        p.shapes = {{ShapeKind::sphere, Eigen::Vector3d(r, 0, 0), Eigen::Isometry3d::Identity()}};
        p.T_world_body = Eigen::Isometry3d::Identity();
        p.T_world_body.translation() = container.T_world_object * Eigen::Vector3d(x, y, z);
        p.mass = m.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
        p.friction = m.friction;
        p.rgb = Eigen::Vector3d(0.7, 0.15, 0.05);
        out.push_back(std::move(p));
      }
    }
  }
  require(static_cast<int>(out.size()) == c.particles,
          [&] { return "world: the content of '" + container.name + "' does not fit in it"; });
  return out;
}

void make_cuttable(std::vector<PhysicsBody>& bodies, const std::string& object,
                   const std::string& piece, const std::string& tool, double gap) {
  require(gap > 0.0 && gap < 0.01, "cut: the gap between the halves must be in (0, 0.01) m");
  PhysicsBody* body = nullptr;
  bool tool_found = false;
  for (auto& b : bodies) {
    if (b.name == object) body = &b;
    tool_found = tool_found || b.name == tool;
  }
  require(body != nullptr, [&] { return "cut: unknown object '" + object + "'"; });
  require(tool_found, [&] { return "cut: unknown tool '" + tool + "'"; });
  require(!body->fixed, [&] { return "cut: '" + object + "' is fixed"; });
  require(body->shapes.size() == 1 && body->shapes.front().kind != ShapeKind::sphere, [&] {
    return "cut: '" + object + "' must be one box, cylinder or capsule to be cut in two";
  });
  const Shape& whole = body->shapes.front();
  // Cut across the shape's longest axis, through its centre; each half keeps
  // the shape's kind and spans its side less half the gap.
  int axis = 2;
  double half_length = 0.0;  // of the whole along the axis
  switch (whole.kind) {
    case ShapeKind::box:
      whole.size.maxCoeff(&axis);
      half_length = whole.size[axis];
      break;
    case ShapeKind::cylinder:
      half_length = whole.size.y();
      break;
    case ShapeKind::capsule:
      half_length = whole.size.y() + whole.size.x();
      break;
    case ShapeKind::sphere:
      break;
  }
  const double half_piece = 0.5 * (half_length - 0.5 * gap);
  const double centre = 0.5 * (half_length + 0.5 * gap);
  CutSplit split;
  split.piece = piece;
  split.passes = {tool};
  const Eigen::Vector3d u = whole.T_body_shape.linear().col(axis);
  split.plane_point = whole.T_body_shape.translation();
  split.plane_normal = u;
  for (const double side : {-1.0, 1.0}) {
    Shape h = whole;
    h.T_body_shape.translation() += side * centre * u;
    switch (whole.kind) {
      case ShapeKind::box:
        h.size[axis] = half_piece;
        break;
      case ShapeKind::cylinder:
        h.size.y() = half_piece;
        break;
      case ShapeKind::capsule:
        // A capsule of the half's length: its cut face is rounded.
        h.size.y() = half_piece - whole.size.x();
        require(h.size.y() > 0.0, [&] { return "cut: '" + object + "' is too short to cut"; });
        break;
      case ShapeKind::sphere:
        break;
    }
    (side < 0 ? split.kept : split.piece_shapes).push_back(h);
  }
  body->split = std::move(split);
}

Eigen::Isometry3d arm_mount(const sim::TabletopWorld& world) {
  // Candidates every 5 cm along the table's four edges, 0.1 m outside it,
  // facing the table's centre; the one whose worst object is farthest inside
  // the comfortable annulus wins (ties: the first, so the choice is fixed).
  const double hx = 0.5 * world.table.size.x() + 0.1;
  const double hy = 0.5 * world.table.size.y() + 0.1;
  std::vector<Eigen::Vector2d> candidates;
  for (double x = -hx; x <= hx + 1e-9; x += 0.05) {
    candidates.emplace_back(x, -hy);
    candidates.emplace_back(x, hy);
  }
  for (double y = -hy; y <= hy + 1e-9; y += 0.05) {
    candidates.emplace_back(-hx, y);
    candidates.emplace_back(hx, y);
  }
  Eigen::Vector2d best = candidates.front();
  double best_margin = -std::numeric_limits<double>::infinity();
  for (const auto& c : candidates) {
    double margin = std::numeric_limits<double>::infinity();
    for (const auto& o : world.objects) {
      const double r = (o.T_world_object.translation().head<2>() - c).norm();
      margin = std::min({margin, r - kReachInner, kReachOuter - r});
    }
    if (margin > best_margin + 1e-9) {
      best_margin = margin;
      best = c;
    }
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(best.x(), best.y(), 0.0);
  T.linear() = Eigen::AngleAxisd(std::atan2(-best.y(), -best.x()), Eigen::Vector3d::UnitZ())
                   .toRotationMatrix();
  return T;
}

sec::Scene reference_scene(const sim::TabletopWorld& world) {
  sec::Scene scene;
  sec::ObjectInfo table;
  table.id = 0;
  table.name = world.table.name;
  table.kinds = {std::string(sec::kGlobalSupportKind)};
  scene.add_object(table);
  int id = 1;
  for (const auto& o : world.objects) {
    sec::ObjectInfo info;
    info.id = id++;
    info.name = o.name;
    if (!o.kind.empty()) info.kinds = {o.kind};
    scene.add_object(info);
  }
  return scene;
}

PhysicsOptions physics_options(const sim::TabletopWorld& world, PhysicsOptions options) {
  options.T_world_base = arm_mount(world);
  return options;
}

}  // namespace aploop::exec
