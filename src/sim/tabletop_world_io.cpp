#include "aploop/sim/tabletop_world_io.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>

#include "aploop/core/error.hpp"
#include "aploop/core/file_io.hpp"
#include "aploop/core/text.hpp"
#include "aploop/core/validate.hpp"
#include "json_fields.hpp"
#include "tabletop_json.hpp"

namespace aploop::sim {
namespace {

using detail::Fields;
using nlohmann::ordered_json;
using ojson = nlohmann::ordered_json;
using nlohmann::json;

Eigen::Vector3d read_vec3(const json& j, const std::string& where) {
  require(j.is_array() && j.size() == 3, [&] { return where + ": must be an array of 3 numbers"; });
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i)
    v[i] = detail::number(j[static_cast<std::size_t>(i)], where + "[" + std::to_string(i) + "]");
  return v;
}

Eigen::Isometry3d read_pose(const json& j, const std::string& where) {
  Fields f(j, where, {"position", "rpy_deg", "quaternion"});
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = read_vec3(f.required("position"), where + ".position");
  const json* rpy = f.optional("rpy_deg");
  const json* q = f.optional("quaternion");
  require(!(rpy && q), [&] { return where + ": give either rpy_deg or quaternion, not both"; });
  if (rpy) {
    const Eigen::Vector3d a = read_vec3(*rpy, where + ".rpy_deg") * (std::numbers::pi / 180.0);
    require(a.cwiseAbs().maxCoeff() <= 4 * std::numbers::pi,
            [&] { return where + ".rpy_deg: angles must be within +-720 deg"; });
    T.linear() = (Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
  } else if (q) {
    require(q->is_array() && q->size() == 4,
            [&] { return where + ".quaternion: must be an array of 4 numbers [w, x, y, z]"; });
    double c[4];
    for (int i = 0; i < 4; ++i)
      c[i] = detail::number((*q)[static_cast<std::size_t>(i)],
                            where + ".quaternion[" + std::to_string(i) + "]");
    const Eigen::Quaterniond quat(c[0], c[1], c[2], c[3]);
    require(std::abs(quat.norm() - 1.0) <= 1e-6, [&] {
      return where + ".quaternion: length " + format_number(quat.norm()) +
             ": must be 1 (within 1e-6)";
    });
    T.linear() = quat.normalized().toRotationMatrix();
  }
  return T;
}

Primitive read_primitive(const json& j, const std::string& where) {
  Fields f(j, where, {"type", "size", "radius", "height", "length", "pose"});
  const std::string type = detail::text(f.required("type"), where + ".type");
  Primitive p;
  if (type == "box") {
    p.type = PrimitiveType::kBox;
    p.size = read_vec3(f.required("size"), where + ".size");
  } else if (type == "cylinder") {
    p.type = PrimitiveType::kCylinder;
    p.radius = detail::number(f.required("radius"), where + ".radius");
    p.length = detail::number(f.required("height"), where + ".height");
  } else if (type == "sphere") {
    p.type = PrimitiveType::kSphere;
    p.radius = detail::number(f.required("radius"), where + ".radius");
  } else if (type == "capsule") {
    p.type = PrimitiveType::kCapsule;
    p.radius = detail::number(f.required("radius"), where + ".radius");
    p.length = detail::number(f.required("length"), where + ".length");
  } else {
    throw Error(where + ".type: '" + printable(type) +
                "': must be box, cylinder, sphere or capsule");
  }
  if (const json* pose = f.optional("pose")) p.T_parent_part = read_pose(*pose, where + ".pose");
  f.only_for(type);
  return p;
}

Shape read_shape(const json& j, const std::string& where) {
  Fields f(j, where,
           {"type", "size", "radius", "height", "length", "thickness", "wall", "base", "segments",
            "parts"});
  const std::string type = detail::text(f.required("type"), where + ".type");
  Shape s;
  const auto num = [&](const char* key) {
    return detail::number(f.required(key), where + "." + key);
  };
  if (type == "box") {
    s.type = ShapeType::kBox;
    s.size = read_vec3(f.required("size"), where + ".size");
  } else if (type == "cylinder") {
    s.type = ShapeType::kCylinder;
    s.radius = num("radius");
    s.height = num("height");
  } else if (type == "sphere") {
    s.type = ShapeType::kSphere;
    s.radius = num("radius");
  } else if (type == "capsule") {
    s.type = ShapeType::kCapsule;
    s.radius = num("radius");
    s.length = num("length");
  } else if (type == "l_block") {
    s.type = ShapeType::kLBlock;
    s.size = read_vec3(f.required("size"), where + ".size");
    s.thickness = num("thickness");
  } else if (type == "shell") {
    s.type = ShapeType::kShell;
    s.radius = num("radius");
    s.height = num("height");
    s.wall = num("wall");
    s.base = num("base");
    if (const json* n = f.optional("segments"))
      s.segments = static_cast<int>(detail::integer(*n, 6, 256, where + ".segments"));
  } else if (type == "compound") {
    s.type = ShapeType::kCompound;
    const json& parts = f.required("parts");
    require(parts.is_array() && !parts.empty() && parts.size() <= 256,
            [&] { return where + ".parts: must be an array of 1 to 256 parts"; });
    for (std::size_t i = 0; i < parts.size(); ++i)
      s.parts.push_back(read_primitive(parts[i], where + ".parts[" + std::to_string(i) + "]"));
  } else {
    throw Error(where + ".type: '" + printable(type) +
                "': must be box, cylinder, sphere, capsule, l_block, shell or compound");
  }
  f.only_for(type);
  return s;
}

}  // namespace

namespace detail {

ojson vec3_json(const Eigen::Vector3d& v) { return ojson::array({v.x(), v.y(), v.z()}); }

ojson pose_to_json(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return {{"position", vec3_json(T.translation())},
          {"quaternion", ojson::array({q.w(), q.x(), q.y(), q.z()})}};
}

ojson primitive_json(const Primitive& p) {
  ojson j = {{"type", primitive_type_name(p.type)}};
  switch (p.type) {
    case PrimitiveType::kBox:
      j["size"] = vec3_json(p.size);
      break;
    case PrimitiveType::kCylinder:
      j["radius"] = p.radius;
      j["height"] = p.length;
      break;
    case PrimitiveType::kSphere:
      j["radius"] = p.radius;
      break;
    case PrimitiveType::kCapsule:
      j["radius"] = p.radius;
      j["length"] = p.length;
      break;
  }
  j["pose"] = pose_to_json(p.T_parent_part);
  return j;
}

ojson shape_to_json(const Shape& s) {
  ojson j = {{"type", shape_type_name(s.type)}};
  switch (s.type) {
    case ShapeType::kBox:
      j["size"] = vec3_json(s.size);
      break;
    case ShapeType::kCylinder:
      j["radius"] = s.radius;
      j["height"] = s.height;
      break;
    case ShapeType::kSphere:
      j["radius"] = s.radius;
      break;
    case ShapeType::kCapsule:
      j["radius"] = s.radius;
      j["length"] = s.length;
      break;
    case ShapeType::kLBlock:
      j["size"] = vec3_json(s.size);
      j["thickness"] = s.thickness;
      break;
    case ShapeType::kShell:
      j["radius"] = s.radius;
      j["height"] = s.height;
      j["wall"] = s.wall;
      j["base"] = s.base;
      j["segments"] = s.segments;
      break;
    case ShapeType::kCompound:
      j["parts"] = ojson::array();
      for (const auto& p : s.parts) j["parts"].push_back(primitive_json(p));
      break;
  }
  return j;
}

}  // namespace detail

TabletopWorld parse_tabletop_world(std::string_view text, const std::string& where) {
  const json j = detail::parse_json(text, where);
  Fields top(j, where, {"format", "name", "comment", "table", "objects"});
  const std::string format = detail::text(top.required("format"), where + ": format");
  require(format == kTabletopFormat || format == kTabletopFormat2, [&] {
    return where + ": format '" + printable(format) + "': must be '" + kTabletopFormat + "' or '" +
           kTabletopFormat2 + "'";
  });
  const bool v2 = format == kTabletopFormat2;
  TabletopWorld w;
  if (const json* n = top.optional("name")) w.name = detail::text(*n, where + ": name");
  if (const json* c = top.optional("comment")) w.comment = detail::text(*c, where + ": comment");
  if (const json* t = top.optional("table")) {
    const std::string tw = where + ": table";
    Fields f(*t, tw, {"name", "kind", "size"});
    if (const json* n = f.optional("name")) w.table.name = detail::text(*n, tw + ".name");
    if (const json* k = f.optional("kind")) w.table.kind = detail::text(*k, tw + ".kind");
    if (const json* s = f.optional("size")) w.table.size = read_vec3(*s, tw + ".size");
  }
  const json& objects = top.required("objects");
  require(objects.is_array(), [&] { return where + ": objects: must be an array"; });
  for (std::size_t i = 0; i < objects.size(); ++i) {
    std::string ow = where + ": objects[" + std::to_string(i) + "]";
    Fields f = v2 ? Fields(objects[i], ow, {"name", "kind", "shape", "pose", "content"})
                  : Fields(objects[i], ow, {"name", "kind", "shape", "pose"});
    TabletopObject o;
    o.name = detail::text(f.required("name"), ow + ".name");
    ow += " '" + printable(o.name) + "'";
    if (const json* k = f.optional("kind")) o.kind = detail::text(*k, ow + ".kind");
    o.shape = read_shape(f.required("shape"), ow + ".shape");
    o.T_world_object = read_pose(f.required("pose"), ow + ".pose");
    if (const json* c = v2 ? f.optional("content") : nullptr) {
      const std::string cw = ow + ".content";
      Fields cf(*c, cw, {"name", "kind", "particles", "radius"});
      Content content;
      content.name = detail::text(cf.required("name"), cw + ".name");
      if (const json* k = cf.optional("kind")) content.kind = detail::text(*k, cw + ".kind");
      if (const json* n = cf.optional("particles")) {
        require(n->is_number_integer(), [&] { return cw + ".particles: must be an integer"; });
        content.particles = n->get<int>();
      }
      if (const json* r = cf.optional("radius")) {
        require(r->is_number(), [&] { return cw + ".radius: must be a number"; });
        content.radius = r->get<double>();
      }
      o.content = content;
    }
    w.objects.push_back(std::move(o));
  }
  require_valid(w.validate(where));
  return w;
}

TabletopWorld read_tabletop_world(const std::filesystem::path& path) {
  return parse_tabletop_world(read_text_file(path), path.string());
}

std::string tabletop_world_to_json(const TabletopWorld& w) {
  const bool v2 = std::any_of(w.objects.begin(), w.objects.end(),
                              [](const TabletopObject& o) { return o.content.has_value(); });
  ojson j = {{"format", v2 ? kTabletopFormat2 : kTabletopFormat}, {"name", w.name}};
  if (!w.comment.empty()) j["comment"] = w.comment;
  j["table"] = {
      {"name", w.table.name}, {"kind", w.table.kind}, {"size", detail::vec3_json(w.table.size)}};
  j["objects"] = ojson::array();
  for (const auto& o : w.objects) {
    ojson oj = {{"name", o.name},
                {"kind", o.kind},
                {"shape", detail::shape_to_json(o.shape)},
                {"pose", detail::pose_to_json(o.T_world_object)}};
    if (o.content) {
      oj["content"] = {{"name", o.content->name},
                       {"kind", o.content->kind},
                       {"particles", o.content->particles},
                       {"radius", o.content->radius}};
    }
    j["objects"].push_back(std::move(oj));
  }
  return j.dump(2) + "\n";
}

}  // namespace aploop::sim
