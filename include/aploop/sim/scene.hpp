#pragma once
// A synthetic world of textured primitives for ray casting: axis-aligned
// boxes, vertical cylinders, the ground plane z = 0, an optional ceiling and
// a sky. Intersection uses a bounding-volume hierarchy over the objects
// (median split), so city-sized scenes stay fast.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "aploop/sim/texture.hpp"

namespace aploop::sim {

struct Material {
  std::shared_ptr<Texture> texture;  ///< null: constant albedo
  double tile_m = 1.0;               ///< World size of one texture repeat [m].
  double albedo = 1.0;               ///< Multiplies the texture value.
};

struct Box {
  Eigen::Vector3d min, max;
  int material = 0;
};

struct Cylinder {  ///< Vertical, closed at both ends.
  Eigen::Vector2d centre;
  double radius = 0.5, z0 = 0.0, z1 = 1.0;
  int material = 0;
};

struct Hit {
  double t = 0.0;          ///< Ray parameter (distance for a unit direction).
  Eigen::Vector3d normal;  ///< Unit, facing the ray origin side.
  Eigen::Vector2d uv;      ///< Surface coordinates [m].
  int material = 0;
};

class Scene {
 public:
  std::vector<Material> materials;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::optional<int> ground_material;  ///< plane z = 0
  std::optional<double> ceiling_height;
  int ceiling_material = 0;
  bool sky = true;  ///< rays that hit nothing see the sky (else black)
  std::shared_ptr<Texture> sky_texture;

  int add_material(Material m);
  /// Builds the BVH; call after adding objects and before intersect.
  void build();
  /// Nearest hit with t in (t_min, t_max), or nothing.
  [[nodiscard]] std::optional<Hit> intersect(const Eigen::Vector3d& origin,
                                             const Eigen::Vector3d& direction, double t_min = 1e-6,
                                             double t_max = 1e6) const;
  /// Radiance seen along a ray, [0, 1]: texture * shading, or the sky.
  /// `pixel_angle` is the angular size of the sample [rad], for filtering.
  [[nodiscard]] float shade(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                            double pixel_angle, double* depth = nullptr) const;
  [[nodiscard]] std::size_t object_count() const { return boxes.size() + cylinders.size(); }

 private:
  struct Node {
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
    int left = -1, right = -1;  ///< children; leaves have left = -1
    int first = 0, count = 0;   ///< object range in order_
  };
  void build_node(int node, int first, int count);
  std::vector<Node> nodes_;
  std::vector<int> order_;  ///< object ids: < boxes.size() boxes, else cylinders
  bool built_ = false;
};

}  // namespace aploop::sim
