#include "aploop/geometry/voxels.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <tuple>

namespace aploop::geometry {
namespace {

// The definition: voxel floor(p / size), centroids in (x, y, z) voxel order,
// each the mean of its points summed in index order (in double).
std::vector<Eigen::Vector3f> reference(const std::vector<Eigen::Vector3f>& pts, float size) {
  std::map<std::tuple<long, long, long>, std::pair<Eigen::Vector3d, int>> voxels;
  for (const auto& p : pts) {
    auto& [sum, n] = voxels[{static_cast<long>(std::floor(p.x() / size)),
                             static_cast<long>(std::floor(p.y() / size)),
                             static_cast<long>(std::floor(p.z() / size))}];
    if (n == 0) sum.setZero();
    sum += p.cast<double>(), ++n;
  }
  std::vector<Eigen::Vector3f> out;
  for (const auto& [k, v] : voxels) out.push_back((v.first / v.second).cast<float>());
  return out;
}

TEST(VoxelCentroids, MatchTheDefinitionBitForBit) {
  std::mt19937 rng(5);
  for (const float spread : {0.2f, 30.0f}) {  // a dense box of voxels, and a sparse one
    std::uniform_real_distribution<float> u(-spread, spread);
    std::vector<Eigen::Vector3f> pts(20000);
    for (auto& p : pts) p = {u(rng), u(rng), 0.5f * u(rng)};
    const auto got = voxel_centroids(pts, 0.005f), want = reference(pts, 0.005f);
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], want[i]) << i;
  }
  EXPECT_TRUE(voxel_centroids({}, 0.005f).empty());
}

}  // namespace
}  // namespace aploop::geometry
