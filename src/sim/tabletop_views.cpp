#include "aploop/sim/tabletop_views.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::sim {

std::string ViewOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.in_range("count", count, 1, 1000);
  v.in_range("distance", distance, 0.1, 10.0);
  v.in_range("height", height, 0.05, 10.0);
  v.in_range("spread_deg", spread_deg, 0.0, 180.0);
  v.in_range("jitter", jitter, 0.0, 0.5);
  v.in_range("aim_jitter", aim_jitter, 0.0, 0.5);
  v.in_range("azimuth_jitter_deg", azimuth_jitter_deg, 0.0, 30.0);
  return v.message();
}

Eigen::Vector3d scene_centre(const TabletopWorld& world) {
  if (world.objects.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
  for (const auto& o : world.objects) {
    for (const auto& p : o.world_parts()) {
      const Eigen::Vector3d c = p.T_parent_part.translation();
      lo = lo.cwiseMin(c - Eigen::Vector3d::Constant(p.bounding_radius()));
      hi = hi.cwiseMax(c + Eigen::Vector3d::Constant(p.bounding_radius()));
    }
  }
  Eigen::Vector3d c = 0.5 * (lo + hi);
  c.z() = std::max(0.0, 0.5 * hi.z());  // aim between the table and the tallest top
  return c;
}

Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  require(x.norm() > 1e-9, "look_at: the camera looks straight up or down");
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

std::vector<Eigen::Isometry3d> front_views(const TabletopWorld& world, const ViewOptions& o,
                                           std::uint64_t seed) {
  require_valid(o.validate());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector3d centre = scene_centre(world);
  std::vector<Eigen::Isometry3d> views;
  for (int k = 0; k < o.count; ++k) {
    const double share = o.count == 1 ? 0.0 : static_cast<double>(k) / (o.count - 1) - 0.5;
    const double azimuth =
        (-90.0 + o.spread_deg * share + o.azimuth_jitter_deg * u(rng)) * std::numbers::pi / 180.0;
    const double d = o.distance + o.jitter * u(rng);
    const double h = o.height + o.jitter * u(rng);
    const Eigen::Vector3d eye(centre.x() + d * std::cos(azimuth),
                              centre.y() + d * std::sin(azimuth), h);
    // Named draws, z first: the order of constructor arguments is
    // unspecified and this is x86-64 GCC's (docs/development.md, "Raspberry
    // Pi"), so one seed gives the same views on a Pi.
    const double az = u(rng), ay = u(rng), ax = u(rng);
    const Eigen::Vector3d aim = centre + o.aim_jitter * Eigen::Vector3d(ax, ay, az);
    views.push_back(look_at(eye, aim));
  }
  return views;
}

}  // namespace aploop::sim
