#include "aploop/geometry/point_index.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "aploop/core/error.hpp"

namespace aploop::geometry {

namespace {

Eigen::Vector3i cell_of(const Eigen::Vector3f& p, float cell) {
  return {static_cast<int>(std::floor(p.x() / cell)), static_cast<int>(std::floor(p.y() / cell)),
          static_cast<int>(std::floor(p.z() / cell))};
}

/// Lexicographic (x, y, z): the order of the cells.
bool before(const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
  return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
}

}  // namespace

PointIndex::PointIndex(std::span<const Eigen::Vector3f> points, float cell)
    : points_(points.begin(), points.end()), cell_(cell) {
  APLOOP_CHECK(cell > 0);
  if (points_.empty()) return;
  std::vector<Eigen::Vector3i> cells(points_.size());
  Eigen::Vector3i hi = Eigen::Vector3i::Constant(std::numeric_limits<int>::min());
  lo_ = Eigen::Vector3i::Constant(std::numeric_limits<int>::max());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    cells[i] = cell_of(points_[i], cell_);
    lo_ = lo_.cwiseMin(cells[i]), hi = hi.cwiseMax(cells[i]);
  }
  const Eigen::Vector3d extent = (hi.cast<double>() - lo_.cast<double>()).array() + 1;
  APLOOP_CHECK(extent.maxCoeff() < double(std::numeric_limits<int>::max()),
               "point index: the points span too many cells");
  dims_ = hi - lo_ + Eigen::Vector3i::Ones();
  // (a dense box of up to 8 cells per point, plus 64k, is cheap to build
  // and to look up; beyond that the occupied cells alone, searched)
  dense_ = extent.prod() <= 8.0 * static_cast<double>(points_.size()) + 65536.0;
  std::vector<std::int64_t> key(points_.size());
  if (dense_) {
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const Eigen::Vector3i k = cells[i] - lo_;
      key[i] = (std::int64_t(k.x()) * dims_.y() + k.y()) * dims_.z() + k.z();
    }
    start_.assign(std::size_t(dims_.x()) * dims_.y() * dims_.z() + 1, 0);
  } else {
    sparse_cells_.resize(points_.size());
    for (std::size_t i = 0; i < points_.size(); ++i) sparse_cells_[i] = cells[i] - lo_;
    std::sort(sparse_cells_.begin(), sparse_cells_.end(), before);
    sparse_cells_.erase(std::unique(sparse_cells_.begin(), sparse_cells_.end()),
                        sparse_cells_.end());
    for (std::size_t i = 0; i < points_.size(); ++i)
      key[i] =
          std::lower_bound(sparse_cells_.begin(), sparse_cells_.end(), cells[i] - lo_, before) -
          sparse_cells_.begin();
    start_.assign(sparse_cells_.size() + 1, 0);
  }
  // Counting sort by cell, stable: ascending point indices within a cell.
  for (const auto k : key) ++start_[static_cast<std::size_t>(k) + 1];
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  order_.resize(points_.size());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::uint32_t i = 0; i < points_.size(); ++i) order_[fill[key[i]]++] = i;
}

// Visits the points of the cells the query box overlaps, x-major, then y,
// then z, and by ascending index within a cell (so that ties of nearest()
// resolve the same way whatever the storage); `fn` returns false to stop.
template <class Fn>
void PointIndex::visit(const Eigen::Vector3f& p, float radius, Fn&& fn) const {
  if (points_.empty()) return;
  const Eigen::Vector3f flo = (p.array() - radius) / cell_, fhi = (p.array() + radius) / cell_;
  const auto clampf = [](float v) {
    return static_cast<int>(std::clamp(std::floor(v), -2.0e9f, 2.0e9f));
  };
  // The box in cells relative to lo_, clamped to [-1, int max] (a box
  // outside the points' on the low side ends below 0).
  const auto rel = [&](float v, int lo) {
    const std::int64_t r = std::int64_t(clampf(v)) - lo;
    return static_cast<int>(std::clamp<std::int64_t>(r, -1, std::numeric_limits<int>::max()));
  };
  Eigen::Vector3i a(rel(flo.x(), lo_.x()), rel(flo.y(), lo_.y()), rel(flo.z(), lo_.z()));
  const Eigen::Vector3i b0(rel(fhi.x(), lo_.x()), rel(fhi.y(), lo_.y()), rel(fhi.z(), lo_.z()));
  a = a.cwiseMax(0);
  const Eigen::Vector3i b = b0.cwiseMin(dims_ - Eigen::Vector3i::Ones());
  if ((a.array() > b.array()).any()) return;
  if (dense_) {
    // Only the cells that the ball meets (the box's corners do not): per
    // column (x, y), the z run within the ball's height over the column's
    // nearest point. The slack covers the rounding of p / cell, so no cell
    // holding a point within `radius` is left out.
    const float slack = 1e-3f * cell_ + 1e-6f * (p.cwiseAbs().maxCoeff() + radius);
    const float r2 = (radius + slack) * (radius + slack);
    const auto gap = [&](int k, int lo, float v) {  // v to the slab of cell k
      const float c0 = static_cast<float>(k + lo) * cell_, c1 = c0 + cell_;
      return v < c0 ? c0 - v : v > c1 ? v - c1 : 0.0f;
    };
    for (int x = a.x(); x <= b.x(); ++x) {
      const float dx = gap(x, lo_.x(), p.x());
      if (dx * dx > r2) continue;
      for (int y = a.y(); y <= b.y(); ++y) {
        const float dy = gap(y, lo_.y(), p.y());
        const float h2 = r2 - dx * dx - dy * dy;
        if (h2 < 0) continue;
        const float h = std::sqrt(h2) + slack;
        const int z0 = std::max(a.z(), rel((p.z() - h) / cell_, lo_.z()));
        const int z1 = std::min(b.z(), rel((p.z() + h) / cell_, lo_.z()));
        if (z0 > z1) continue;
        // The z run of cells (x, y, z0 .. z1) is contiguous.
        const std::size_t c = (std::size_t(x) * dims_.y() + y) * dims_.z();
        for (std::uint32_t k = start_[c + z0]; k < start_[c + z1 + 1]; ++k)
          if (!fn(order_[k])) return;
      }
    }
    return;
  }
  for (int x = a.x(); x <= b.x(); ++x)
    for (int y = a.y(); y <= b.y(); ++y) {
      auto it = std::lower_bound(sparse_cells_.begin(), sparse_cells_.end(),
                                 Eigen::Vector3i(x, y, a.z()), before);
      for (; it != sparse_cells_.end() && it->x() == x && it->y() == y && it->z() <= b.z(); ++it) {
        const auto c = static_cast<std::size_t>(it - sparse_cells_.begin());
        for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k)
          if (!fn(order_[k])) return;
      }
    }
}

std::optional<std::pair<std::size_t, float>> PointIndex::nearest(const Eigen::Vector3f& p,
                                                                 float radius) const {
  std::optional<std::pair<std::size_t, float>> best;
  float r2 = radius * radius;
  visit(p, radius, [&](std::uint32_t i) {
    const float d2 = (points_[i] - p).squaredNorm();
    if (d2 <= r2) r2 = d2, best = {{i, 0.0f}};
    return true;
  });
  if (best) best->second = std::sqrt(r2);
  return best;
}

std::vector<std::uint32_t> PointIndex::within(const Eigen::Vector3f& p, float radius) const {
  std::vector<std::uint32_t> out;
  within(p, radius, out);
  return out;
}

void PointIndex::within(const Eigen::Vector3f& p, float radius,
                        std::vector<std::uint32_t>& out) const {
  out.clear();
  const float r2 = radius * radius;
  visit(p, radius, [&](std::uint32_t i) {
    if ((points_[i] - p).squaredNorm() <= r2) out.push_back(i);
    return true;
  });
}

bool PointIndex::any_within(const Eigen::Vector3f& p, float radius) const {
  bool found = false;
  const float r2 = radius * radius;
  visit(p, radius, [&](std::uint32_t i) {
    found = (points_[i] - p).squaredNorm() <= r2;
    return !found;
  });
  return found;
}

}  // namespace aploop::geometry
