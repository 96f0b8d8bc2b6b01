#include "aploop/sim/tabletop_random.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/sim/tabletop_truth.hpp"

namespace aploop::sim {
namespace {

enum class Role { kFlatTop, kContainer, kOther };

struct Candidate {
  TabletopObject object;
  double half_height = 0.0;  // of the bounding box, in the world (after rotation)
  double footprint = 0.0;    // radius of a circle on the x-y plane holding the object
  Role role = Role::kOther;
  double inner = 0.0;  // flat top: inscribed radius; container: free radius inside
  double top = 0.0;    // flat top: height of the top over the bottom; container: base
};

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Candidate make_candidate(std::mt19937_64& rng, bool small) {
  Candidate c;
  Shape& s = c.object.shape;
  const double k = small ? 0.6 : 1.0;  // small objects fit on tops and in containers
  const int type = small ? static_cast<int>(rng() % 3) : static_cast<int>(rng() % 6);
  switch (type) {
    case 0:  // sphere
      s.type = ShapeType::kSphere;
      s.radius = uniform(rng, 0.02, 0.045) * k;
      c.half_height = c.footprint = s.radius;
      c.object.kind = "ball";
      break;
    case 1: {  // box
      s.type = ShapeType::kBox;
      // Named draws, z first: the order of constructor arguments is
      // unspecified and this is x86-64 GCC's (docs/development.md,
      // "Raspberry Pi"), so one seed gives the same world on a Pi.
      const double sz = uniform(rng, 0.03, 0.10), sy = uniform(rng, 0.04, 0.12),
                   sx = uniform(rng, 0.04, 0.12);
      s.size = Eigen::Vector3d(sx, sy, sz) * k;
      c.half_height = 0.5 * s.size.z();
      c.footprint = 0.5 * std::hypot(s.size.x(), s.size.y());
      c.role = Role::kFlatTop;
      c.inner = 0.5 * std::min(s.size.x(), s.size.y());
      c.top = s.size.z();
      c.object.kind = "box";
      break;
    }
    case 2:  // upright cylinder
      s.type = ShapeType::kCylinder;
      s.radius = uniform(rng, 0.025, 0.05) * k;
      s.height = uniform(rng, 0.04, 0.12) * k;
      c.half_height = 0.5 * s.height;
      c.footprint = s.radius;
      c.role = Role::kFlatTop;
      c.inner = s.radius;
      c.top = s.height;
      c.object.kind = "can";
      break;
    case 3:  // lying capsule
      s.type = ShapeType::kCapsule;
      s.radius = uniform(rng, 0.015, 0.03);
      s.length = uniform(rng, 0.05, 0.12);
      c.half_height = s.radius;
      c.footprint = 0.5 * s.length + s.radius;
      c.object.kind = "vegetable";
      break;
    case 4:  // cup or bowl
    case 5:  // plate
      s.type = ShapeType::kShell;
      s.segments = 24;
      if (type == 4) {
        s.radius = uniform(rng, 0.045, 0.08);
        s.height = uniform(rng, 0.05, 0.10);
        s.wall = 0.004;
        s.base = 0.006;
        c.object.kind = "container";
      } else {
        s.radius = uniform(rng, 0.07, 0.11);
        s.height = 0.02;
        s.wall = 0.005;
        s.base = 0.005;
        c.object.kind = "plate";
      }
      c.half_height = 0.5 * s.height;
      c.footprint = s.radius / std::cos(std::numbers::pi / s.segments);
      c.role = Role::kContainer;
      c.inner = s.radius - s.wall;
      c.top = s.base;
      break;
  }
  return c;
}

}  // namespace

std::string RandomTableOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.in_range("min_objects", min_objects, 1, 30);
  v.in_range("max_objects", max_objects, min_objects, 30);
  v.in_range("stack_probability", stack_probability, 0.0, 1.0);
  v.in_range("area_x", area_x, 0.05, 0.55);
  v.in_range("area_y", area_y, 0.05, 0.35);
  v.in_range("clearance", clearance, 0.002, 0.1);
  return v.message();
}

TabletopWorld random_tabletop_world(std::uint64_t seed, const RandomTableOptions& o) {
  require_valid(o.validate());
  std::mt19937_64 rng(seed);
  TabletopWorld world;
  world.name = "random-" + std::to_string(seed);
  world.comment = "aploop sim tabletop --world random --seed " + std::to_string(seed);
  const int wanted =
      o.min_objects +
      static_cast<int>(rng() % static_cast<std::uint64_t>(o.max_objects - o.min_objects + 1));
  std::vector<Candidate> placed;
  std::vector<int> count_by_kind;
  for (int attempt = 0; attempt < 40 * wanted && static_cast<int>(placed.size()) < wanted;
       ++attempt) {
    // Stack onto (or into) an earlier object that has room, or stand on the table.
    int support = -1;
    if (!placed.empty() && uniform(rng, 0, 1) < o.stack_probability) {
      const int s = static_cast<int>(rng() % placed.size());
      if (placed[static_cast<std::size_t>(s)].role != Role::kOther) support = s;
    }
    Candidate c = make_candidate(rng, support >= 0);
    const double yaw = uniform(rng, -std::numbers::pi, std::numbers::pi);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    if (c.object.shape.type == ShapeType::kCapsule)
      T.linear() = T.linear() * Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY());
    if (support < 0) {
      const double y = uniform(rng, -o.area_y, o.area_y), x = uniform(rng, -o.area_x, o.area_x);
      T.translation() = Eigen::Vector3d(x, y, c.half_height);  // y drawn first, as above
    } else {
      const Candidate& s = placed[static_cast<std::size_t>(support)];
      const double room =
          (s.role == Role::kContainer ? s.inner - o.clearance : s.inner) - c.footprint;
      if (room <= 0) continue;
      const double r = uniform(rng, 0, room), a = uniform(rng, 0, 2 * std::numbers::pi);
      const Eigen::Vector3d base = s.object.T_world_object.translation();
      T.translation() = Eigen::Vector3d(base.x() + r * std::cos(a), base.y() + r * std::sin(a),
                                        base.z() - s.half_height + s.top + c.half_height);
    }
    c.object.T_world_object = T;
    c.object.name = "candidate";
    world.objects.push_back(c.object);
    // Keep it when it touches its support (or the table) and keeps the
    // clearance from every other body.
    const int self = static_cast<int>(world.objects.size());  // body index
    const int support_body = support < 0 ? 0 : support + 1;
    bool ok = true;
    for (int b = 0; b < self && ok; ++b) {
      const double d = body_distance(world, self, b);
      ok = b == support_body ? std::abs(d) <= 1e-6 : d >= o.clearance;
    }
    if (!ok) {
      world.objects.pop_back();
      continue;
    }
    int k = 1;
    for (const auto& p : placed) k += p.object.kind == c.object.kind ? 1 : 0;
    world.objects.back().name = c.object.kind + " " + std::to_string(k);
    c.object.name = world.objects.back().name;
    placed.push_back(c);
  }
  APLOOP_CHECK(!world.objects.empty(), "no object placed");
  APLOOP_CHECK(world.validate().empty(), world.validate());
  return world;
}

}  // namespace aploop::sim
