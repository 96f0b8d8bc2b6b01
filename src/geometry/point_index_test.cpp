#include "aploop/geometry/point_index.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace aploop::geometry {
namespace {

// Brute force over all points; ties of nearest() go to the point visited
// last in the index's order, so only the distance is compared there.
void check_against_brute_force(const std::vector<Eigen::Vector3f>& pts, float cell,
                               std::mt19937& rng, float spread) {
  const PointIndex index(pts, cell);
  std::uniform_real_distribution<float> u(-spread, spread), r(0.0f, 3 * cell);
  for (int q = 0; q < 300; ++q) {
    Eigen::Vector3f p;
    if (q % 3 == 0) {
      p = pts[rng() % pts.size()];
    } else {
      // Named draws in x86-64 GCC's order (the last argument first): a call's
      // argument order is unspecified (docs/development.md, "Raspberry Pi").
      const float z = u(rng), y = u(rng), x = u(rng);
      p = Eigen::Vector3f(x, y, z);
    }
    const float radius = r(rng);
    std::vector<std::uint32_t> want;
    float best = radius * radius;
    bool any = false;
    for (std::uint32_t i = 0; i < pts.size(); ++i) {
      const float d2 = (pts[i] - p).squaredNorm();
      if (d2 <= radius * radius) want.push_back(i), any = true;
      best = std::min(best, d2);
    }
    auto got = index.within(p, radius);
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, want);
    EXPECT_EQ(index.any_within(p, radius), any);
    const auto n = index.nearest(p, radius);
    ASSERT_EQ(n.has_value(), any);
    if (n) {
      EXPECT_FLOAT_EQ(n->second, std::sqrt(best));
      EXPECT_FLOAT_EQ((pts[n->first] - p).squaredNorm(), best);
    }
  }
}

TEST(PointIndex, MatchesBruteForceOnACompactCloud) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.1f, 0.1f);
  std::vector<Eigen::Vector3f> pts(2000);
  for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
  check_against_brute_force(pts, 0.01f, rng, 0.12f);
}

TEST(PointIndex, MatchesBruteForceOnFarApartClusters) {
  // Two clusters 100 m apart: too many cells for a dense box.
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-0.05f, 0.05f);
  std::vector<Eigen::Vector3f> pts;
  // Named draws in x86-64 GCC's order (z first), as above.
  for (int i = 0; i < 500; ++i) {
    const float z = u(rng), y = u(rng), x = u(rng);
    pts.emplace_back(x, y, z);
  }
  for (int i = 0; i < 500; ++i) {
    const float z = -50 + u(rng), y = u(rng), x = 100 + u(rng);
    pts.emplace_back(x, y, z);
  }
  check_against_brute_force(pts, 0.01f, rng, 0.06f);
  const PointIndex index(pts, 0.01f);
  EXPECT_TRUE(index.any_within({100, 0, -50}, 0.1f));
  EXPECT_FALSE(index.any_within({50, 0, -25}, 1.0f));
}

TEST(PointIndex, EmptyAndQueriesFarOutside) {
  const std::vector<Eigen::Vector3f> none;
  const PointIndex empty(none, 0.01f);
  EXPECT_FALSE(empty.any_within({0, 0, 0}, 1.0f));
  EXPECT_FALSE(empty.nearest({0, 0, 0}, 1.0f));
  const std::vector<Eigen::Vector3f> one{{1, 2, 3}};
  const PointIndex single(one, 0.01f);
  EXPECT_FALSE(single.any_within({-1e6f, 1e6f, 0}, 0.5f));
  EXPECT_TRUE(single.any_within({1, 2, 3.004f}, 0.005f));
  EXPECT_EQ(single.within({1, 2, 3}, 1e3f).size(), 1u);  // a query box much larger than the points
}

TEST(PointIndex, NearestTiesGoToTheLastPointOfTheVisitOrder) {
  // Two points at the same distance in one cell: the higher index, as the
  // hash grid this index replaced did (it kept each cell's points in order).
  const std::vector<Eigen::Vector3f> pts{{0.25f, 0.5f, 0.5f}, {0.75f, 0.5f, 0.5f}};
  const PointIndex index(pts, 1.0f);
  EXPECT_EQ(index.nearest({0.5f, 0.5f, 0.5f}, 1.0f)->first, 1u);
}

}  // namespace
}  // namespace aploop::geometry
