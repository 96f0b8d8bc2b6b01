#include "aploop/sim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "aploop/core/error.hpp"

namespace aploop::sim {
namespace {

struct Aabb {
  Eigen::Vector3d lo, hi;
};

// Slab test (Kay & Kajiya 1986); returns entry/exit distances.
bool slab(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& o,
          const Eigen::Vector3d& inv, double& t0, double& t1, int* axis = nullptr,
          double* sign = nullptr) {
  t0 = -1e300;
  t1 = 1e300;
  for (int a = 0; a < 3; ++a) {
    double n = (lo[a] - o[a]) * inv[a], f = (hi[a] - o[a]) * inv[a];
    double s = -1.0;
    if (n > f) {
      std::swap(n, f);
      s = 1.0;
    }
    if (std::isnan(n)) {  // ray parallel to the slab with the origin on a face
      n = -1e300;
      f = 1e300;
    }
    if (n > t0) {
      t0 = n;
      if (axis) *axis = a;
      if (sign) *sign = s;
    }
    t1 = std::min(t1, f);
  }
  return t0 <= t1;
}

}  // namespace

int Scene::add_material(Material m) {
  require(m.tile_m > 0.0, "scene: material tile size must be > 0");
  materials.push_back(std::move(m));
  return static_cast<int>(materials.size()) - 1;
}

void Scene::build() {
  const int n = static_cast<int>(object_count());
  for (const auto& b : boxes) {
    require((b.max - b.min).minCoeff() > 0.0, "scene: box with empty extent");
    require(b.material >= 0 && b.material < static_cast<int>(materials.size()),
            "scene: bad material");
  }
  for (const auto& c : cylinders) {
    require(c.radius > 0.0 && c.z1 > c.z0, "scene: degenerate cylinder");
    require(c.material >= 0 && c.material < static_cast<int>(materials.size()),
            "scene: bad material");
  }
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0);
  nodes_.clear();
  nodes_.reserve(2 * n + 1);
  nodes_.push_back({});
  if (n > 0) build_node(0, 0, n);
  built_ = true;
}

void Scene::build_node(int node, int first, int count) {
  auto bounds = [&](int id) -> Aabb {
    if (id < static_cast<int>(boxes.size())) return {boxes[id].min, boxes[id].max};
    const auto& c = cylinders[id - boxes.size()];
    return {{c.centre.x() - c.radius, c.centre.y() - c.radius, c.z0},
            {c.centre.x() + c.radius, c.centre.y() + c.radius, c.z1}};
  };
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (int i = first; i < first + count; ++i) {
    const Aabb b = bounds(order_[i]);
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  nodes_[node].lo = lo;
  nodes_[node].hi = hi;
  nodes_[node].first = first;
  nodes_[node].count = count;
  if (count <= 2) return;
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int mid = first + count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                   [&](int a, int b) {
                     const Aabb A = bounds(a), B = bounds(b);
                     return A.lo[axis] + A.hi[axis] < B.lo[axis] + B.hi[axis];
                   });
  const int left = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  nodes_.push_back({});
  nodes_[node].left = left;
  nodes_[node].right = left + 1;
  build_node(left, first, mid - first);
  build_node(left + 1, mid, first + count - mid);
}

std::optional<Hit> Scene::intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                    double t_min, double t_max) const {
  APLOOP_CHECK(built_, "call build() before intersect()");
  std::optional<Hit> best;
  double t_best = t_max;
  // Ground and ceiling planes.
  if (ground_material && d.z() < 0.0) {
    const double t = -o.z() / d.z();
    if (t > t_min && t < t_best) {
      t_best = t;
      const Eigen::Vector3d p = o + t * d;
      best = Hit{t, Eigen::Vector3d::UnitZ(), {p.x(), p.y()}, *ground_material};
    }
  }
  if (ceiling_height && d.z() > 0.0) {
    const double t = (*ceiling_height - o.z()) / d.z();
    if (t > t_min && t < t_best) {
      t_best = t;
      const Eigen::Vector3d p = o + t * d;
      best = Hit{t, -Eigen::Vector3d::UnitZ(), {p.x(), p.y()}, ceiling_material};
    }
  }
  if (nodes_.empty() || object_count() == 0) return best;
  const Eigen::Vector3d inv = d.cwiseInverse();
  // Front-to-back traversal: the nearer child is visited first so t_best
  // shrinks early and prunes the farther subtree.
  int stack[64];
  double entry[64];
  int top = 0;
  {
    double n0, n1;
    if (!slab(nodes_[0].lo, nodes_[0].hi, o, inv, n0, n1) || n1 <= t_min) return best;
    stack[top] = 0;
    entry[top++] = n0;
  }
  while (top > 0) {
    --top;
    if (entry[top] >= t_best) continue;
    const Node& nd = nodes_[stack[top]];
    if (nd.left >= 0) {
      double a0, a1, b0, b1;
      const bool hit_a =
          slab(nodes_[nd.left].lo, nodes_[nd.left].hi, o, inv, a0, a1) && a1 > t_min && a0 < t_best;
      const bool hit_b = slab(nodes_[nd.right].lo, nodes_[nd.right].hi, o, inv, b0, b1) &&
                         b1 > t_min && b0 < t_best;
      if (hit_a && hit_b) {
        const bool a_first = a0 <= b0;
        stack[top] = a_first ? nd.right : nd.left;
        entry[top++] = a_first ? b0 : a0;
        stack[top] = a_first ? nd.left : nd.right;
        entry[top++] = a_first ? a0 : b0;
      } else if (hit_a) {
        stack[top] = nd.left;
        entry[top++] = a0;
      } else if (hit_b) {
        stack[top] = nd.right;
        entry[top++] = b0;
      }
      continue;
    }
    for (int i = nd.first; i < nd.first + nd.count; ++i) {
      const int id = order_[i];
      if (id < static_cast<int>(boxes.size())) {
        const Box& b = boxes[id];
        double t0, t1, sign = -1.0;
        int axis = 0;
        if (!slab(b.min, b.max, o, inv, t0, t1, &axis, &sign)) continue;
        // Outside: entry face; inside (rooms seen from within): exit face.
        double t = t0;
        Eigen::Vector3d normal = Eigen::Vector3d::Zero();
        if (t0 > t_min) {
          normal[axis] = sign;
        } else {
          t = t1;
          const Eigen::Vector3d p = o + t1 * d;
          int exit_axis = 0;
          ((p - b.min).cwiseAbs().cwiseMin((b.max - p).cwiseAbs())).minCoeff(&exit_axis);
          axis = exit_axis;
          normal[axis] = d[axis] > 0 ? -1.0 : 1.0;
        }
        if (t <= t_min || t >= t_best) continue;
        const Eigen::Vector3d p = o + t * d;
        Eigen::Vector2d uv;
        if (axis == 2) {
          uv = {p.x(), p.y()};
        } else if (axis == 0) {
          uv = {p.y(), p.z()};
        } else {
          uv = {p.x(), p.z()};
        }
        t_best = t;
        best = Hit{t, normal, uv, b.material};
      } else {
        const Cylinder& c = cylinders[id - boxes.size()];
        // Side: |(o + t d)_xy - c|^2 = r^2.
        const Eigen::Vector2d oc = o.head<2>() - c.centre, dxy = d.head<2>();
        const double A = dxy.squaredNorm(), B = oc.dot(dxy),
                     C = oc.squaredNorm() - c.radius * c.radius;
        if (A > 1e-18) {
          const double disc = B * B - A * C;
          if (disc >= 0.0) {
            const double sq = std::sqrt(disc);
            for (double t : {(-B - sq) / A, (-B + sq) / A}) {
              if (t <= t_min || t >= t_best) continue;
              const double z = o.z() + t * d.z();
              if (z < c.z0 || z > c.z1) continue;
              const Eigen::Vector2d q = oc + t * dxy;
              Eigen::Vector3d n(q.x(), q.y(), 0.0);
              n /= c.radius;
              if (n.dot(d) > 0) n = -n;
              t_best = t;
              best = Hit{t, n, {std::atan2(q.y(), q.x()) * c.radius, z}, c.material};
              break;
            }
          }
        }
        // Caps.
        if (std::abs(d.z()) > 1e-18) {
          for (double zc : {c.z0, c.z1}) {
            const double t = (zc - o.z()) / d.z();
            if (t <= t_min || t >= t_best) continue;
            const Eigen::Vector3d p = o + t * d;
            if ((p.head<2>() - c.centre).squaredNorm() > c.radius * c.radius) continue;
            t_best = t;
            best =
                Hit{t, Eigen::Vector3d(0, 0, d.z() > 0 ? -1.0 : 1.0), {p.x(), p.y()}, c.material};
          }
        }
      }
    }
  }
  return best;
}

float Scene::shade(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double pixel_angle,
                   double* depth) const {
  const auto hit = intersect(o, d);
  if (depth) *depth = hit ? hit->t : 0.0;
  if (!hit) {
    if (!sky) return 0.0f;
    // Sky: brighter toward the horizon, clouds from a texture in direction space.
    const double el = std::asin(std::clamp(d.z(), -1.0, 1.0));
    float v = static_cast<float>(0.95 - 0.35 * std::max(0.0, el) / 1.5708);
    if (sky_texture) {
      const double az = std::atan2(d.y(), d.x());
      const float cloud = sky_texture->sample(az * 160.0, el * 320.0, pixel_angle * 320.0);
      v = 0.7f * v + 0.3f * cloud;
    }
    return v;
  }
  const Material& m = materials[hit->material];
  float albedo = static_cast<float>(m.albedo);
  if (m.texture) {
    const double texels_per_m = m.texture->size() / m.tile_m;
    const double cos_inc = std::max(std::abs(hit->normal.dot(d)), 0.25);
    const double footprint = hit->t * pixel_angle / cos_inc * texels_per_m;
    albedo *= m.texture->sample(hit->uv.x() * texels_per_m, hit->uv.y() * texels_per_m, footprint);
  }
  // Fixed key light plus ambient, so faces of one box differ in brightness.
  static const Eigen::Vector3d light = Eigen::Vector3d(0.4, 0.25, 0.88).normalized();
  const float lambert = static_cast<float>(std::max(0.0, hit->normal.dot(light)));
  return albedo * (0.55f + 0.45f * lambert);
}

}  // namespace aploop::sim
