#pragma once
// Test-only: a tiny ray caster for tabletop scenes made of oriented boxes on
// the plane z = 0 (several boxes may form one object, e.g. an L-block or a
// knife holder), giving organized labelled clouds like the sensor's, and the
// exact access set of box-made objects by sweeping dense samples of A.
// The real renderer (sim tabletop) has more shapes; these tests only need
// known geometry.

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "aploop/core/direction_set.hpp"
#include "aploop/geometry/cloud.hpp"

namespace aploop::geometry::testing {

struct Box {
  Eigen::Vector3d centre, half;  ///< Axis-aligned in the world (enough here).
  std::uint32_t label = 2;
  [[nodiscard]] bool contains(const Eigen::Vector3d& p, double eps = 0) const {
    return ((p - centre).cwiseAbs().array() < half.array() - eps).all();
  }
};

inline constexpr std::uint32_t kTableLabel = 1;

/// Camera at `eye` looking at `target`, z up; optical frame x right, y down.
inline Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << x, y, z;
  T.translation() = eye;
  return T;
}

/// Ray casts boxes and the table (|x|,|y| <= table_half) at w x h pixels.
/// `noise` scales the axial sigma of the sensor model; `lateral_px` (pixels,
/// as the sim camera's lateral noise) takes each pixel's depth and label from
/// a ray a little off its centre, and puts the point on the centre's ray: at
/// an occlusion edge one object's depth lands on its neighbour's pixels.
inline Cloud render(const std::vector<Box>& boxes, const Eigen::Isometry3d& T_world_camera,
                    int w = 160, int h = 120, double f = 140, double noise = 0,
                    double table_half = 0.5, unsigned seed = 1, double lateral_px = 0) {
  Cloud c;
  c.source = "synthetic";
  c.width = w, c.height = h;
  c.T_cloud_sensor = T_world_camera;
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0, 1);
  const Eigen::Vector3d o = T_world_camera.translation();
  const auto ray = [&](double u, double v) {
    return Eigen::Vector3d((u - w / 2.0) / f, (v - h / 2.0) / f, 1);
  };
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const double du = lateral_px > 0 ? lateral_px * gauss(rng) : 0,
                   dv = lateral_px > 0 ? lateral_px * gauss(rng) : 0;
      const Eigen::Vector3d d = (T_world_camera.linear() * ray(u + du, v + dv)).normalized();
      double best = 1e9;
      std::uint32_t label = 0;
      if (d.z() < 0) {
        const double t = -o.z() / d.z();
        const Eigen::Vector3d p = o + t * d;
        if (std::abs(p.x()) <= table_half && std::abs(p.y()) <= table_half)
          best = t, label = kTableLabel;
      }
      for (const auto& b : boxes) {  // slab test
        double t0 = 0, t1 = 1e9;
        for (int k = 0; k < 3; ++k) {
          const double inv = 1 / d[k];
          double a = (b.centre[k] - b.half[k] - o[k]) * inv,
                 e = (b.centre[k] + b.half[k] - o[k]) * inv;
          if (a > e) std::swap(a, e);
          t0 = std::max(t0, a), t1 = std::min(t1, e);
        }
        if (t0 <= t1 && t0 < best) best = t0, label = b.label;
      }
      if (label == 0) continue;
      const Eigen::Vector3d pc = T_world_camera.inverse() * (o + best * d);
      const double z =
          pc.z() + noise * (0.0012 + 0.0019 * (pc.z() - 0.4) * (pc.z() - 0.4)) * gauss(rng);
      // (without lateral noise pc is on the pixel's own ray already)
      const Eigen::Vector3d p =
          T_world_camera * (lateral_px > 0 ? Eigen::Vector3d(ray(u, v) * z) : pc * (z / pc.z()));
      c.points.push_back(p.cast<float>());
      c.rgb.push_back({200, 200, 200});
      c.labels.push_back(label);
      c.pixel.push_back(static_cast<std::uint32_t>(v * w + u));
    }
  return c;
}

/// Exact (up to sampling) access set of the union of boxes `moving` with
/// respect to `obstacles` (and the table when `table`): d is free when no
/// sample of A's volume, moved by s d (0 < s <= travel), enters an obstacle.
inline DirectionSet sweep_truth(const std::vector<Box>& moving, const std::vector<Box>& obstacles,
                                bool table, double travel, std::size_t n, double eps = 1e-6) {
  std::vector<Eigen::Vector3d> samples;
  for (const auto& b : moving)
    for (int i = 0; i <= 8; ++i)
      for (int j = 0; j <= 8; ++j)
        for (int k = 0; k <= 8; ++k)
          samples.push_back(b.centre +
                            (Eigen::Array3d(i, j, k) / 4 - 1).matrix().cwiseProduct(b.half));
  return DirectionSet::from_predicate(n, [&](const Eigen::Vector3d& d) {
    for (int s = 1; s <= 50; ++s)
      for (const auto& p : samples) {
        const Eigen::Vector3d q = p + d * (travel * s / 50);
        if (table && q.z() < -eps) return false;
        for (const auto& o : obstacles)
          if (o.contains(q, eps)) return false;
      }
    return true;
  });
}

}  // namespace aploop::geometry::testing
