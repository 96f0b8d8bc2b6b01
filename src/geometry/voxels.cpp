#include "aploop/geometry/voxels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "aploop/core/error.hpp"

namespace aploop::geometry {

std::vector<Eigen::Vector3f> voxel_centroids(std::span<const Eigen::Vector3f> points, float size) {
  APLOOP_CHECK(size > 0);
  // Voxel (x, y, z) = floor(p / size), 21 bits per axis: +-1 km at 1 mm
  // voxels, enough for any tabletop. The centroids come out in voxel order
  // (x, then y, then z), each summed over its points in index order.
  constexpr std::int64_t kHalf = 1 << 20;
  std::vector<std::int64_t> keys(points.size());
  Eigen::Array3i lo = Eigen::Array3i::Constant(std::numeric_limits<int>::max()), hi = -lo;
  bool wraps = false;
  for (std::size_t i = 0; i < points.size(); ++i) {
    Eigen::Array3i c;
    for (int a = 0; a < 3; ++a) {
      const auto v = static_cast<std::int64_t>(std::floor(points[i][a] / size));
      wraps |= v < -kHalf || v >= kHalf;
      c[a] = static_cast<int>((v + kHalf) & 0x1fffff);
    }
    keys[i] = (std::int64_t(c.x()) << 42) | (std::int64_t(c.y()) << 21) | c.z();
    lo = lo.min(c), hi = hi.max(c);
  }
  if (points.empty()) return {};
  // Voxel slot of every point: through a dense box of voxels when it is
  // small (no hashing), else by sorting (key, index).
  std::vector<std::uint32_t> slot_of(points.size());
  std::vector<std::int64_t> slot_key;
  const Eigen::Array3d extent = (hi - lo).cast<double>() + 1;
  if (!wraps && extent.prod() <= 4.0 * static_cast<double>(points.size()) + (1 << 20)) {
    const Eigen::Array3i dims = hi - lo + 1;
    std::vector<std::uint32_t> box(std::size_t(dims.x()) * dims.y() * dims.z(), UINT32_MAX);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto k = keys[i];
      const int x = static_cast<int>(k >> 42) - lo.x(),
                y = static_cast<int>((k >> 21) & 0x1fffff) - lo.y(),
                z = static_cast<int>(k & 0x1fffff) - lo.z();
      std::uint32_t& b = box[(std::size_t(x) * dims.y() + y) * dims.z() + z];
      if (b == UINT32_MAX) b = static_cast<std::uint32_t>(slot_key.size()), slot_key.push_back(k);
      slot_of[i] = b;
    }
  } else {
    std::vector<std::pair<std::int64_t, std::uint32_t>> items(points.size());
    for (std::uint32_t i = 0; i < points.size(); ++i) items[i] = {keys[i], i};
    std::sort(items.begin(), items.end());
    for (const auto& [k, i] : items) {
      if (slot_key.empty() || slot_key.back() != k) slot_key.push_back(k);
      slot_of[i] = static_cast<std::uint32_t>(slot_key.size() - 1);
    }
  }
  std::vector<Eigen::Vector3d> sum(slot_key.size(), Eigen::Vector3d::Zero());
  std::vector<std::uint32_t> count(slot_key.size(), 0);
  for (std::size_t i = 0; i < points.size(); ++i)
    sum[slot_of[i]] += points[i].cast<double>(), ++count[slot_of[i]];
  std::vector<std::uint32_t> by_key(slot_key.size());
  for (std::uint32_t s = 0; s < by_key.size(); ++s) by_key[s] = s;
  std::sort(by_key.begin(), by_key.end(),
            [&](std::uint32_t a, std::uint32_t b) { return slot_key[a] < slot_key[b]; });
  std::vector<Eigen::Vector3f> out;
  out.reserve(by_key.size());
  for (const auto s : by_key) out.push_back((sum[s] / static_cast<double>(count[s])).cast<float>());
  return out;
}

}  // namespace aploop::geometry
