#include "aploop/exec/observe.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::exec {
namespace {

// Height of the top face of a fixed body made of boxes (the table).
double top_of(const PhysicsBody& body) {
  double top = -std::numeric_limits<double>::infinity();
  for (const auto& s : body.shapes) {
    const Eigen::Isometry3d T = body.T_world_body * s.T_body_shape;
    // The largest z of the shape's corners (boxes) or its extent (others).
    const Eigen::Vector3d e =
        s.kind == ShapeKind::box ? s.size
                                 : Eigen::Vector3d(s.size.x(), s.size.x(), s.size.y() + s.size.x());
    double z = T.translation().z();
    for (int k = 0; k < 3; ++k) z += std::abs(T.linear()(2, k)) * e[k];
    top = std::max(top, z);
  }
  return top;
}

bool inside(const PhysicsWorld& world, const PhysicsBody& holder, const Eigen::Vector3d& p) {
  return holder.cavity.valid() && holder.cavity.contains(world.pose(holder.name).inverse() * p);
}

}  // namespace

double content_fraction_in(const PhysicsWorld& world, std::string_view content,
                           std::string_view holder) {
  const PhysicsBody* h = nullptr;
  for (const auto& b : world.bodies()) {
    if (b.name == holder) h = &b;
  }
  require(h != nullptr, [&] { return "observe: unknown holder '" + std::string(holder) + "'"; });
  int n = 0, in = 0;
  for (const auto& b : world.bodies()) {
    if (b.content != content) continue;
    ++n;
    in += inside(world, *h, world.pose(b.name).translation()) ? 1 : 0;
  }
  return n > 0 ? static_cast<double>(in) / n : 0.0;
}

std::string ObserveOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.in_range("content_hidden", content_hidden, 0.0, 1.0);
  v.in_range("content_touch", content_touch, 0.0, 1.0);
  v.in_range("min_support_cosine", min_support_cosine, 0.0, 1.0);
  v.positive("fallen_depth", fallen_depth);
  return v.message();
}

void add_pieces(const PhysicsWorld& world, sec::Scene& scene,
                const std::function<bool(const std::string&)>& present) {
  for (const auto& b : world.bodies()) {
    if (b.piece_of.empty() || scene.find(b.name)) continue;
    const auto origin = scene.find(b.piece_of);
    if (!origin || !scene.present(*origin)) continue;
    sec::ObjectInfo info;
    for (std::size_t i = 0; i < scene.size(); ++i)
      info.id = std::max(info.id, scene.object(i).id + 1);
    info.name = b.name;
    info.kinds = scene.object(*origin).kinds;
    info.properties = scene.object(*origin).properties;
    info.origin = static_cast<int>(*origin);
    const bool seen = present(b.name);
    scene.add_object(std::move(info), seen);
  }
}

Observation observe_contacts(const PhysicsWorld& world, const sec::Scene& reference,
                             const ObserveOptions& options) {
  require_valid(options.validate());
  std::map<std::string, const PhysicsBody*, std::less<>> bodies;
  for (const auto& b : world.bodies()) bodies[b.name] = &b;

  Observation out;
  out.contacts = world.contacts();
  double table_top = 0.0;
  bool have_table = false;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    if (!reference.object(i).is_global_support()) continue;
    const auto it = bodies.find(reference.name(i));
    require(it != bodies.end(), [&] {
      return "observe: the global support '" + reference.name(i) + "' is not a body of the world";
    });
    table_top = top_of(*it->second);
    have_table = true;
  }
  require(have_table, "observe: the reference scene has no global support (table)");

  std::set<std::string, std::less<>> contents;  // simulated as particles
  for (const auto& b : world.bodies()) {
    if (!b.content.empty()) contents.insert(b.content);
  }
  sec::Scene& scene = out.scene;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const auto it = bodies.find(reference.name(i));
    bool present = it != bodies.end();
    // A content's presence is decided from its particles below.
    require(present || !reference.present(i) || contents.contains(reference.name(i)), [&] {
      return "observe: '" + reference.name(i) + "' is present in the scene but not in the world";
    });
    if (present && !reference.object(i).is_global_support()) {
      present = world.pose(reference.name(i)).translation().z() > table_top - options.fallen_depth;
    }
    scene.add_object(reference.object(i), present);
  }
  add_pieces(world, scene, [&](const std::string& piece) {
    return world.pose(piece).translation().z() > table_top - options.fallen_depth;
  });
  // Contents (hidden objects) stay with their container while still unseen.
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const int c = reference.content(i);
    if (c != sec::kNone && scene.present(i) && !scene.present(static_cast<std::size_t>(c))) {
      scene.set_content(i, c);
    }
  }

  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  std::vector<double> best_cosine(scene.size(), -1.0);
  for (const auto& c : out.contacts) {
    if (c.a == "hand" || c.b == "hand") {
      out.held.push_back(c.a == "hand" ? c.b : c.a);
      continue;
    }
    if (c.a == "arm" || c.b == "arm") {
      out.arm_collisions.push_back(c.a == "arm" ? c.b : c.a);
      continue;
    }
    const auto ia = scene.find(c.a);
    const auto ib = scene.find(c.b);
    if (!ia || !ib || !scene.present(*ia) || !scene.present(*ib)) continue;
    scene.set_rel(*ia, *ib, sec::Rel::kT);
    // b rests on a when the normal from a to b points up, and vice versa.
    const double cos_ab = c.normal_a_b.dot(up);
    const auto consider = [&](std::size_t above, std::size_t below, double cosine) {
      if (scene.is_global_support(above) || cosine < options.min_support_cosine) return;
      if (cosine > best_cosine[above]) {
        best_cosine[above] = cosine;
        scene.set_support(above, static_cast<int>(below));
      }
    };
    consider(*ib, *ia, cos_ab);
    consider(*ia, *ib, -cos_ab);
  }
  // Contents as particles: where are they? (see the header for the mapping)
  std::map<std::string, std::vector<Eigen::Vector3d>, std::less<>> particles;
  for (const auto& b : world.bodies()) {
    if (!b.content.empty()) particles[b.content].push_back(world.pose(b.name).translation());
  }
  for (const auto& [content, points] : particles) {
    const auto k = scene.find(content);
    if (!k) continue;
    std::vector<std::pair<std::string, double>> where;
    std::map<std::string, int> count;
    for (const auto& p : points) {
      std::string holder;
      for (const auto& b : world.bodies()) {
        if (b.cavity.valid() && inside(world, b, p)) {
          holder = b.name;
          break;
        }
      }
      if (holder.empty() && p.z() > table_top - 0.01) {
        for (std::size_t i = 0; i < scene.size(); ++i) {
          if (scene.is_global_support(i)) holder = scene.name(i);
        }
      }
      if (!holder.empty()) ++count[holder];
    }
    const double n = static_cast<double>(points.size());
    for (const auto& [holder, c] : count) where.emplace_back(holder, c / n);
    out.contents.emplace_back(content, where);
    const auto container = reference.container_of(*k);
    const auto fraction = [&](const std::string& holder) {
      const auto it = count.find(holder);
      return it == count.end() ? 0.0 : it->second / n;
    };
    if (container && scene.present(*container) &&
        fraction(scene.name(*container)) >= options.content_hidden) {
      continue;  // still inside, unseen
    }
    // Appeared: touching its holders, resting on the main one.
    std::optional<std::size_t> main_holder;
    double best = 0.0;
    std::vector<std::size_t> holders;
    for (const auto& [holder, c] : count) {
      const auto h = scene.find(holder);
      if (!h || !scene.present(*h) || c / n < options.content_touch) continue;
      holders.push_back(*h);
      if (c / n > best) {
        best = c / n;
        main_holder = *h;
      }
    }
    if (!main_holder) continue;  // gone (off the table)
    if (container) scene.set_content(*container, sec::kNone);
    scene.set_present(*k, true);
    for (const std::size_t h : holders) scene.set_rel(*k, h, sec::Rel::kT);
    scene.set_support(*k, static_cast<int>(*main_holder));
  }
  for (std::size_t i = 0; i < scene.size(); ++i) {
    if (scene.present(i) && !scene.is_global_support(i) && scene.support(i) == sec::kNone) {
      out.unsupported.push_back(scene.name(i));
    }
  }
  std::sort(out.held.begin(), out.held.end());
  std::sort(out.arm_collisions.begin(), out.arm_collisions.end());
  return out;
}

}  // namespace aploop::exec
