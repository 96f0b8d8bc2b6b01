#include "aploop/fleet/synthetic_keyframes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::fleet {

std::string SyntheticCameraOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.positive("max_range", max_range)
      .in_range("min_elevation_deg", min_elevation_deg, -90.0, 90.0)
      .in_range("max_elevation_deg", max_elevation_deg, -90.0, 90.0)
      .fail_if(min_elevation_deg >= max_elevation_deg, "min_elevation_deg >= max_elevation_deg")
      .at_least("max_features", max_features, 1)
      .in_range("clutter_fraction", clutter_fraction, 0.0, 10.0)
      .non_negative("bearing_sigma", bearing_sigma)
      .non_negative("rho_relative_sigma", rho_relative_sigma)
      .in_range("flipped_bits", flipped_bits, 0, 256);
  return v.message();
}

namespace {

Descriptor random_descriptor(std::mt19937_64& rng) {
  Descriptor d;
  for (std::size_t i = 0; i < d.size(); i += 8) {
    const std::uint64_t x = rng();
    for (std::size_t b = 0; b < 8; ++b) d[i + b] = static_cast<std::uint8_t>(x >> (8 * b));
  }
  return d;
}

Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  // Named draws, z first: the order of constructor arguments is unspecified
  // and this is x86-64 GCC's (docs/development.md, "Raspberry Pi"), so one
  // seed gives the same keyframes on every platform.
  const double z = n(rng), y = n(rng), x = n(rng);
  return Eigen::Vector3d(x, y, z).normalized();
}

}  // namespace

Landmarks sample_landmarks(const sim::Scene& scene, const std::vector<Eigen::Vector3d>& viewpoints,
                           int rays_per_viewpoint, double max_range, unsigned seed) {
  Landmarks out;
  std::mt19937_64 rng(seed);
  for (const Eigen::Vector3d& o : viewpoints)
    for (int r = 0; r < rays_per_viewpoint; ++r) {
      const Eigen::Vector3d dir = random_unit(rng);
      const auto hit = scene.intersect(o, dir, 1e-6, max_range);
      if (!hit) continue;
      out.positions.push_back(o + hit->t * dir);
      out.descriptors.push_back(random_descriptor(rng));
      out.saliency.push_back(static_cast<float>(std::uniform_real_distribution<double>(0, 1)(rng)));
    }
  return out;
}

std::vector<std::pair<double, Eigen::Isometry3d>> keyframe_poses(const sim::PathDesign& path,
                                                                 double t0, double t1, double dt,
                                                                 double min_distance,
                                                                 double min_rotation_deg) {
  require(dt > 0 && t1 >= t0, "keyframe_poses: need dt > 0 and t1 >= t0");
  std::vector<std::pair<double, Eigen::Isometry3d>> out;
  const auto pose = [&](double t) {
    const sim::Waypoint w = path(t);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(w.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = w.position;
    return T;
  };
  const double min_rot = min_rotation_deg * std::numbers::pi / 180;
  for (double t = t0; t <= t1 + 1e-9; t += dt) {
    const Eigen::Isometry3d T = pose(t);
    if (!out.empty()) {
      const Eigen::Isometry3d& last = out.back().second;
      const double moved = (T.translation() - last.translation()).norm();
      const double turned = Eigen::AngleAxisd(last.linear().transpose() * T.linear()).angle();
      if (moved < min_distance && turned < min_rot) continue;
    }
    out.emplace_back(t, T);
  }
  return out;
}

std::vector<Keyframe> synthetic_keyframes(const sim::Scene& scene, const Landmarks& landmarks,
                                          const SyntheticRobot& robot,
                                          const SyntheticCameraOptions& options, unsigned seed) {
  require_valid(options.validate());
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0, 1);
  std::uniform_real_distribution<double> uniform(0, 1);
  const Sim3 T_odom_world = robot.T_world_odom.inverse();
  const double s_ow = T_odom_world.scale;  // odometry units per metre
  const double sin_lo = std::sin(options.min_elevation_deg * std::numbers::pi / 180);
  const double sin_hi = std::sin(options.max_elevation_deg * std::numbers::pi / 180);
  std::vector<Keyframe> out;
  std::uint64_t next_id = 0;
  for (const auto& [stamp, T_world_body] : robot.keyframes) {
    Keyframe kf;
    kf.robot = robot.robot;
    kf.session = robot.session;
    kf.id = next_id++;
    kf.stamp = stamp;
    kf.T_odom_body = T_odom_world.apply(T_world_body);
    // Seen through an alias: the view of another place, instead of the true
    // view or (in_addition) beside it.
    std::vector<std::pair<Eigen::Isometry3d, bool>> views{{T_world_body, false}};
    for (const SyntheticAlias& a : robot.aliases)
      if (stamp >= a.from && stamp <= a.to) {
        if (!a.in_addition) views.clear();
        views.emplace_back(a.T_seen_true * T_world_body, true);
      }
    std::size_t n_visible = 0;
    for (const auto& [T_world_view, aliased] : views) {
      const Eigen::Isometry3d T_view_world = T_world_view.inverse();
      const Eigen::Vector3d centre = T_world_view.translation();
      std::vector<std::size_t> visible;
      for (std::size_t i = 0; i < landmarks.positions.size(); ++i) {
        const Eigen::Vector3d d = landmarks.positions[i] - centre;
        const double range = d.norm();
        if (range > options.max_range || range < 0.05) continue;
        const Eigen::Vector3d in_cam = T_view_world.linear() * d;
        const double sin_el = in_cam.z() / range;
        if (sin_el < sin_lo || sin_el > sin_hi) continue;
        const auto hit = scene.intersect(centre, d / range, 1e-6, range + 1.0);
        if (!hit || hit->t < range - 0.02) continue;  // occluded
        visible.push_back(i);
      }
      std::sort(visible.begin(), visible.end(), [&](std::size_t x, std::size_t y) {
        return landmarks.saliency[x] > landmarks.saliency[y];
      });
      const std::size_t keep = static_cast<std::size_t>(options.max_features) / views.size();
      if (visible.size() > keep) visible.resize(keep);
      n_visible += visible.size();
      for (std::size_t i : visible) {
        const Eigen::Vector3d p_cam = T_view_world * landmarks.positions[i];
        const double range = p_cam.norm();
        KeyframeFeature f;
        const double nz = gauss(rng), ny = gauss(rng), nx = gauss(rng);  // as in random_unit
        const Eigen::Vector3d noise(nx, ny, nz);
        f.bearing = (p_cam / range + options.bearing_sigma * noise).normalized();
        const double rho_true = 1.0 / (range * s_ow);
        const double sigma = options.rho_relative_sigma * rho_true;
        f.rho = std::max(rho_true + sigma * gauss(rng), 0.05 * rho_true);
        f.rho_variance = sigma * sigma;
        f.descriptor = landmarks.descriptors[i];
        for (int b = 0; b < options.flipped_bits; ++b) {
          const auto bit = static_cast<std::size_t>(rng() % 256);
          f.descriptor[bit >> 3] ^= static_cast<std::uint8_t>(1u << (bit & 7));
        }
        const auto id = static_cast<std::int64_t>(i) + (aliased ? kAliasIdOffset : 0);
        f.track_id = static_cast<std::int32_t>(i);
        kf.features.push_back(f);
        kf.map_points.push_back({id, kf.T_odom_cam() * f.point_cam(), f.depth_sigma()});
      }
    }
    const int clutter = static_cast<int>(options.clutter_fraction * static_cast<double>(n_visible));
    for (int c = 0; c < clutter; ++c) {
      KeyframeFeature f;
      f.bearing = random_unit(rng);
      const double range = 0.5 + 5.0 * uniform(rng);
      f.rho = 1.0 / (range * s_ow);
      f.rho_variance = std::pow(options.rho_relative_sigma * f.rho, 2);
      f.descriptor = random_descriptor(rng);
      kf.features.push_back(f);
    }
    out.push_back(std::move(kf));
  }
  return out;
}

}  // namespace aploop::fleet
