#include "aploop/sim/tabletop_world.hpp"

#include <cmath>
#include <numbers>
#include <set>

#include "aploop/core/validate.hpp"

namespace aploop::sim {
namespace {

Primitive make_box(const Eigen::Vector3d& size, const Eigen::Vector3d& centre) {
  Primitive p;
  p.type = PrimitiveType::kBox;
  p.size = size;
  p.T_parent_part.translation() = centre;
  return p;
}

Primitive make_round(PrimitiveType type, double radius, double length) {
  Primitive p;
  p.type = type;
  p.radius = radius;
  p.length = length;
  return p;
}

// The rotation part is a rotation (orthonormal, det +1) and all is finite.
bool is_rigid(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  return T.matrix().allFinite() &&
         (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
         std::abs(R.determinant() - 1.0) < 1e-6;
}

}  // namespace

const char* primitive_type_name(PrimitiveType t) {
  switch (t) {
    case PrimitiveType::kBox:
      return "box";
    case PrimitiveType::kCylinder:
      return "cylinder";
    case PrimitiveType::kSphere:
      return "sphere";
    case PrimitiveType::kCapsule:
      return "capsule";
  }
  return "?";
}

const char* shape_type_name(ShapeType t) {
  switch (t) {
    case ShapeType::kBox:
      return "box";
    case ShapeType::kCylinder:
      return "cylinder";
    case ShapeType::kSphere:
      return "sphere";
    case ShapeType::kCapsule:
      return "capsule";
    case ShapeType::kLBlock:
      return "l_block";
    case ShapeType::kShell:
      return "shell";
    case ShapeType::kCompound:
      return "compound";
  }
  return "?";
}

double Primitive::bounding_radius() const {
  switch (type) {
    case PrimitiveType::kBox:
      return 0.5 * size.norm();
    case PrimitiveType::kCylinder:
      return std::hypot(radius, 0.5 * length);
    case PrimitiveType::kSphere:
      return radius;
    case PrimitiveType::kCapsule:
      return radius + 0.5 * length;
  }
  return 0.0;
}

std::string Primitive::validate(const std::string& what) const {
  Validator v(what);
  switch (type) {
    case PrimitiveType::kBox:
      v.positive("size[0]", size.x()).positive("size[1]", size.y()).positive("size[2]", size.z());
      break;
    case PrimitiveType::kCylinder:
      v.positive("radius", radius).positive("height", length);
      break;
    case PrimitiveType::kSphere:
      v.positive("radius", radius);
      break;
    case PrimitiveType::kCapsule:
      v.positive("radius", radius).non_negative("length", length);
      break;
  }
  // 10 m: far beyond a tabletop, and keeps products of sizes finite.
  v.check(bounding_radius() <= 10.0, "size", bounding_radius(), "a part within 10 m");
  v.fail_if(!is_rigid(T_parent_part), "pose: rotation not orthonormal or values not finite");
  return v.message();
}

std::vector<Primitive> Shape::expand() const {
  switch (type) {
    case ShapeType::kBox:
      return {make_box(size, Eigen::Vector3d::Zero())};
    case ShapeType::kCylinder:
      return {make_round(PrimitiveType::kCylinder, radius, height)};
    case ShapeType::kSphere:
      return {make_round(PrimitiveType::kSphere, radius, 0.0)};
    case ShapeType::kCapsule:
      return {make_round(PrimitiveType::kCapsule, radius, length)};
    case ShapeType::kLBlock: {
      const Eigen::Vector3d h = 0.5 * size;
      const double t = thickness;
      return {make_box({size.x(), size.y(), t}, {0, 0, -h.z() + 0.5 * t}),
              make_box({t, size.y(), size.z() - t}, {-h.x() + 0.5 * t, 0, 0.5 * t})};
    }
    case ShapeType::kShell: {
      std::vector<Primitive> parts;
      Primitive disc = make_round(PrimitiveType::kCylinder, radius, base);
      disc.T_parent_part.translation() = Eigen::Vector3d(0, 0, -0.5 * height + 0.5 * base);
      parts.push_back(disc);
      // Each wall box spans one side of the regular polygon whose apothem is
      // `radius`: side length 2 r tan(pi / n), so neighbours meet at the
      // outer corners and the ring has no gaps.
      const double side = 2.0 * radius * std::tan(std::numbers::pi / segments);
      const double wall_height = height - base;
      for (int k = 0; k < segments; ++k) {
        const double a = 2.0 * std::numbers::pi * k / segments;
        Primitive b = make_box({wall, side, wall_height}, Eigen::Vector3d::Zero());
        b.T_parent_part.linear() =
            Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        b.T_parent_part.translation() = Eigen::Vector3d((radius - 0.5 * wall) * std::cos(a),
                                                        (radius - 0.5 * wall) * std::sin(a),
                                                        -0.5 * height + base + 0.5 * wall_height);
        parts.push_back(b);
      }
      return parts;
    }
    case ShapeType::kCompound:
      return parts;
  }
  return {};
}

std::string Shape::validate(const std::string& what) const {
  // The four primitives carry their own checks, under the same field names.
  if (type == ShapeType::kBox || type == ShapeType::kCylinder || type == ShapeType::kSphere ||
      type == ShapeType::kCapsule) {
    return expand().front().validate(what);
  }
  Validator v(what);
  switch (type) {
    case ShapeType::kLBlock:
      v.positive("size[0]", size.x()).positive("size[1]", size.y()).positive("size[2]", size.z());
      v.positive("thickness", thickness);
      v.check(thickness < size.x() && thickness < size.z(), "thickness", thickness,
              "< size[0] and < size[2]");
      break;
    case ShapeType::kShell:
      v.positive("radius", radius).positive("height", height).positive("wall", wall);
      v.positive("base", base);
      v.check(wall < radius, "wall", wall, "< radius");
      v.check(base < height, "base", base, "< height");
      v.in_range("segments", segments, 6, 256);
      break;
    case ShapeType::kCompound:
      v.check(!parts.empty() && parts.size() <= 256, "parts", static_cast<long long>(parts.size()),
              "1 to 256 parts");
      break;
    default:
      break;
  }
  if (!v.ok()) return v.message();
  const auto prims = expand();
  for (std::size_t i = 0; i < prims.size(); ++i) {
    const auto m = prims[i].validate(what + ".parts[" + std::to_string(i) + "]");
    if (!m.empty()) return m;
  }
  return "";
}

std::vector<Primitive> TabletopObject::world_parts() const {
  auto parts = shape.expand();
  for (auto& p : parts) p.T_parent_part = T_world_object * p.T_parent_part;
  return parts;
}

Primitive Table::part() const { return make_box(size, Eigen::Vector3d(0, 0, -0.5 * size.z())); }

std::vector<Body> TabletopWorld::bodies() const {
  std::vector<Body> out;
  out.push_back({table.name, table.kind, {table.part()}});
  for (const auto& o : objects) out.push_back({o.name, o.kind, o.world_parts()});
  return out;
}

int TabletopWorld::find(const std::string& n) const {
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (objects[i].name == n) return static_cast<int>(i);
  return -1;
}

std::string TabletopWorld::validate(const std::string& where) const {
  Validator v(where + ": table");
  v.positive("size[0]", table.size.x()).positive("size[1]", table.size.y());
  v.positive("size[2]", table.size.z());
  v.check(table.size.maxCoeff() <= 20.0, "size", table.size.maxCoeff(), "<= 20 m");
  v.fail_if(table.name.empty(), "empty name");
  if (!v.ok()) return v.message();
  // Labels are 16-bit in the label images.
  if (objects.size() > 1000) return where + ": more than 1000 objects";
  std::set<std::string> names{table.name};
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const auto& o = objects[i];
    const std::string what = where + ": objects[" + std::to_string(i) + "] '" + o.name + "'";
    if (o.name.empty()) return where + ": objects[" + std::to_string(i) + "]: empty name";
    if (!names.insert(o.name).second) return what + ": name used twice";
    if (!is_rigid(o.T_world_object)) return what + ": pose not a finite rigid transform";
    if (o.T_world_object.translation().norm() > 20.0) return what + ": pose more than 20 m away";
    const auto m = o.shape.validate(what + ": shape");
    if (!m.empty()) return m;
  }
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const auto& o = objects[i];
    if (!o.content) continue;
    const Content& c = *o.content;
    Validator cv(where + ": objects[" + std::to_string(i) + "] '" + o.name + "': content");
    cv.fail_if(c.name.empty(), "empty name");
    cv.fail_if(names.count(c.name) > 0, "name '" + c.name + "' is an object's");
    cv.in_range("particles", c.particles, 1, 500);
    cv.in_range("radius", c.radius, 0.002, 0.03);
    cv.fail_if(o.shape.type != ShapeType::kShell,
               "needs an open container (shape 'shell') to hold its particles");
    if (cv.ok()) {
      // Packed on a cubic grid of spacing 2.1 r inside the shell's inner
      // cylinder: does the content fit?
      const double inner = o.shape.radius - o.shape.wall - c.radius;
      const double depth = o.shape.height - o.shape.base - 2.0 * c.radius;
      const double pitch = 2.1 * c.radius;
      int per_layer = 0;
      for (double x = -inner; x <= inner + 1e-12; x += pitch) {
        for (double y = -inner; y <= inner + 1e-12; y += pitch) {
          per_layer += x * x + y * y <= inner * inner ? 1 : 0;
        }
      }
      const int layers = depth >= 0.0 ? static_cast<int>(depth / pitch) + 1 : 0;
      cv.fail_if(per_layer * layers < c.particles,
                 std::to_string(c.particles) + " particles do not fit in the container (room for " +
                     std::to_string(per_layer * layers) + ")");
    }
    if (!cv.ok()) return cv.message();
    names.insert(c.name);
  }
  return "";
}

}  // namespace aploop::sim
