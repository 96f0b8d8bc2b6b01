#pragma once
// A grid over a fixed set of points for radius and nearest queries at one
// scale (the voxel scale of SEM extraction and access cones). Simpler and
// faster than a k-d tree when the query radius is known up front.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace aploop::geometry {

class PointIndex {
 public:
  /// `cell` [m] should be about the usual query radius.
  PointIndex(std::span<const Eigen::Vector3f> points, float cell);

  /// Nearest point within `radius` of `p`: (index, distance).
  [[nodiscard]] std::optional<std::pair<std::size_t, float>> nearest(const Eigen::Vector3f& p,
                                                                     float radius) const;
  /// Is any point within `radius` of `p`?
  [[nodiscard]] bool any_within(const Eigen::Vector3f& p, float radius) const;
  /// Indices of the points within `radius` of `p` (any order).
  [[nodiscard]] std::vector<std::uint32_t> within(const Eigen::Vector3f& p, float radius) const;
  /// The same into `out` (cleared first), which keeps its storage across calls.
  void within(const Eigen::Vector3f& p, float radius, std::vector<std::uint32_t>& out) const;
  [[nodiscard]] const std::vector<Eigen::Vector3f>& points() const { return points_; }

 private:
  template <class Fn>
  void visit(const Eigen::Vector3f& p, float radius, Fn&& fn) const;
  std::vector<Eigen::Vector3f> points_;
  float cell_;
  // The cells of the points' bounding box, x-major then y, z fastest; cell
  // c holds order_[start_[c] .. start_[c + 1]) (ascending indices). When the
  // box has too many cells for the points (far-apart clusters), only the
  // occupied cells are kept, sorted by cell, and found by binary search.
  Eigen::Vector3i lo_ = Eigen::Vector3i::Zero(), dims_ = Eigen::Vector3i::Zero();
  bool dense_ = true;
  std::vector<std::uint32_t> start_;
  std::vector<std::uint32_t> order_;
  std::vector<Eigen::Vector3i> sparse_cells_;  // !dense_: occupied cells - lo_, ascending
};

}  // namespace aploop::geometry
