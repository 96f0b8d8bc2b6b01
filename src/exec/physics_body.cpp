#include "aploop/exec/physics_body.hpp"

#include <array>
#include <set>

#include "aploop/core/validate.hpp"

namespace aploop::exec {

std::string validate_bodies(const std::vector<PhysicsBody>& bodies) {
  static const std::set<std::string, std::less<>> kReserved = {
      "world", "hand",  "finger_left", "finger_right", "flange", "arm_base", "arm",
      "link1", "link2", "link3",       "link4",        "link5",  "link6",    "link7"};
  std::set<std::string, std::less<>> seen;
  for (const auto& body : bodies) {
    if (body.name.empty()) return "physics body: empty name";
    if (kReserved.contains(body.name)) {
      return "physics body " + body.name + ": the name is reserved for the robot";
    }
    if (!seen.insert(body.name).second) return "physics body " + body.name + ": name used twice";
    Validator v("physics body " + body.name);
    if (!body.fixed) v.positive("mass", body.mass);
    v.positive("friction", body.friction);
    v.fail_if(body.shapes.empty(), "no shapes");
    for (std::size_t i = 0; i < body.shapes.size(); ++i) {
      const auto& s = body.shapes[i];
      const std::string field = "shapes[" + std::to_string(i) + "].size";
      v.positive(field + ".x", s.size.x());
      if (s.kind == ShapeKind::box || s.kind == ShapeKind::cylinder ||
          s.kind == ShapeKind::capsule) {
        v.positive(field + ".y", s.size.y());
      }
      if (s.kind == ShapeKind::box) v.positive(field + ".z", s.size.z());
    }
    v.fail_if(!body.T_world_body.matrix().allFinite(), "pose is not finite");
    v.non_negative("cavity.radius", body.cavity.radius);
    v.fail_if(body.cavity.radius > 0.0 && body.cavity.top <= body.cavity.bottom,
              "cavity: top must be above bottom");
    if (body.split) {
      v.fail_if(body.fixed, "a fixed body cannot be cut");
      v.fail_if(body.split->piece.empty() || body.split->piece == body.name,
                "split: the piece needs a name of its own");
      v.fail_if(body.split->kept.empty() || body.split->piece_shapes.empty(),
                "split: both halves need shapes");
      v.fail_if(body.split->plane_normal.norm() < 1e-9, "split: the plane normal is zero");
    }
    v.fail_if(!body.content.empty() && body.content == body.name,
              "a particle must not carry its content's name");
    if (!v.ok()) return v.message();
  }
  for (const auto& body : bodies) {
    if (!body.split) continue;
    if (seen.contains(body.split->piece) || kReserved.contains(body.split->piece)) {
      return "physics body " + body.name + ": the piece name '" + body.split->piece + "' is taken";
    }
    seen.insert(body.split->piece);
  }
  return "";
}

std::string_view to_string(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::box:
      return "box";
    case ShapeKind::cylinder:
      return "cylinder";
    case ShapeKind::sphere:
      return "sphere";
    case ShapeKind::capsule:
      return "capsule";
  }
  return "?";
}

}  // namespace aploop::exec
