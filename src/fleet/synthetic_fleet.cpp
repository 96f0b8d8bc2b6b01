#include "aploop/fleet/synthetic_fleet.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include "aploop/core/error.hpp"

namespace aploop::fleet {
namespace {

sim::PathDesign circle(Eigen::Vector2d c, double r, double v, double phase, double h) {
  return [=](double t) {
    const double a = phase + v * t / r;
    sim::Waypoint w;
    w.position = Eigen::Vector3d(c.x() + r * std::cos(a), c.y() + r * std::sin(a), h);
    w.yaw = a + std::numbers::pi / 2;
    return w;
  };
}

sim::PathDesign ellipse(Eigen::Vector2d c, double rx, double ry, double v, double phase, double h) {
  const double mean_r = (rx + ry) / 2;
  return [=](double t) {
    const double a = phase + v * t / mean_r;
    sim::Waypoint w;
    w.position = Eigen::Vector3d(c.x() + rx * std::cos(a), c.y() + ry * std::sin(a), h);
    w.yaw = std::atan2(ry * std::cos(a), -rx * std::sin(a));
    return w;
  };
}

Eigen::Isometry3d pose_at(const sim::PathDesign& path, double t) {
  const sim::Waypoint w = path(t);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(w.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = w.position;
  return T;
}

}  // namespace

// Different but overlapping paths (they cross): the WheelPis circle at
// 0.3 m (in the office around the two pillars, not overlapping each other:
// they meet only through the FlyPi), the FlyPi flies an ellipse at 0.8 m.
std::vector<FleetPlan> fleet_plans(const std::string& world, double duration) {
  if (world == "office")
    return {{"wheelpi1", circle({-1.8, 0.0}, 1.0, 0.5, 0.0, 0.3), 0, duration},
            {"wheelpi2", circle({1.8, 0.0}, 1.0, 0.5, std::numbers::pi, 0.3), 4, duration},
            {"flypi", ellipse({0.0, 0.0}, 2.6, 1.3, 0.6, 1.0, 0.8), 10, duration}};
  if (world == "indoor")
    return {{"wheelpi1", circle({-0.5, 0.0}, 1.2, 0.5, 0.0, 0.3), 0, duration},
            {"wheelpi2", circle({0.6, 0.2}, 1.2, 0.5, std::numbers::pi, 0.3), 4, duration},
            {"flypi", ellipse({0.0, 0.0}, 2.0, 1.3, 0.6, 1.0, 0.8), 10, duration}};
  throw Error("fleet scenario: unknown world '" + world + "' (known: office, indoor)");
}

SyntheticWorld make_synthetic_world(const std::string& world) {
  (void)fleet_plans(world, 1);  // names the world when it is unknown
  SyntheticWorld w{world, sim::make_scene(world, sim::Preset::kShort, 1), {}};
  std::vector<Eigen::Vector3d> viewpoints;
  const double xmax = world == "office" ? 5.5 : 3.5, ymax = world == "office" ? 3.5 : 2.5;
  for (double x = -xmax; x <= xmax; x += 0.5)
    for (double y = -ymax; y <= ymax; y += 0.5)
      for (double z : {0.3, 1.2}) viewpoints.emplace_back(x, y, z);
  w.landmarks = sample_landmarks(w.spec.scene, viewpoints, 20, 6.0, 4);
  return w;
}

std::vector<SyntheticFleetRobot> synthetic_fleet(const SyntheticWorld& w, unsigned seed,
                                                 bool distractors, double duration,
                                                 std::uint64_t session, const std::string& only) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto ps = fleet_plans(w.name, duration);
  SyntheticCameraOptions camera;
  camera.max_range = 4.0;
  std::vector<SyntheticFleetRobot> out;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    SyntheticFleetRobot f;
    SyntheticRobot& r = f.robot;
    r.robot = ps[i].robot;
    r.session = session;
    r.keyframes = keyframe_poses(ps[i].path, ps[i].t0, ps[i].t1, 0.05, 0.25, 15);
    r.T_world_odom.R =
        Eigen::AngleAxisd(std::numbers::pi * u(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    // Named draws, z first: the order of constructor arguments is
    // unspecified and this is x86-64 GCC's (docs/development.md, "Raspberry
    // Pi"), so one seed gives the same fleet on every platform.
    const double tz = 0.3 * u(rng), ty = 2 * u(rng), tx = 2 * u(rng);
    r.T_world_odom.t = Eigen::Vector3d(tx, ty, tz);
    r.T_world_odom.scale = std::exp(0.7 * u(rng));
    if (distractors && i > 0) {
      // Once, for 1.5 s (0.75-0.9 m of path), a room that looks exactly like
      // a random place of the first robot's path.
      const double a = ps[i].t0 + 1.0 + 12.0 * (u(rng) + 1) / 2;
      const double place = ps[0].t0 + (ps[0].t1 - ps[0].t0) * (u(rng) + 1) / 2;
      const Eigen::Isometry3d T_seen_true =
          pose_at(ps[0].path, place) * pose_at(ps[i].path, a + 0.75).inverse();
      r.aliases.push_back({a, a + 1.5, T_seen_true});
    }
    if (only.empty() || only == r.robot)
      f.keyframes = synthetic_keyframes(w.spec.scene, w.landmarks, r, camera,
                                        seed * 31 + static_cast<unsigned>(i));
    f.start = ps[i].t0;
    for (std::size_t k = 1; k < r.keyframes.size(); ++k)
      f.travelled +=
          (r.keyframes[k].second.translation() - r.keyframes[k - 1].second.translation()).norm();
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace aploop::fleet
