#include "aploop/fleet/sim3_ransac.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

namespace aploop::fleet {
namespace {

Sim3 known_transform() {
  Sim3 T;
  T.scale = 1.7;
  T.R = Eigen::AngleAxisd(0.9, Eigen::Vector3d(0.2, -0.4, 1.0).normalized()).toRotationMatrix();
  T.t = Eigen::Vector3d(2.0, -1.0, 0.5);
  return T;
}

// n pairs a = T b + noise in a room-sized cloud; the first `outliers` of
// them get an unrelated a.
std::vector<PointPair> make_pairs(const Sim3& T, int n, int outliers, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-3, 3);
  std::normal_distribution<double> g(0, 1);
  std::vector<PointPair> pairs;
  // Named draws in x86-64 GCC's order (the last argument first): a call's
  // argument order is unspecified (docs/development.md, "Raspberry Pi").
  auto draw3 = [&](auto& d, double z_divisor) -> Eigen::Vector3d {
    const double z = d(rng) / z_divisor, y = d(rng), x = d(rng);
    return {x, y, z};
  };
  for (int i = 0; i < n; ++i) {
    PointPair p;
    p.b = draw3(u, 3);
    p.sigma_b = sigma / T.scale;
    p.sigma_a = sigma;
    p.a = T * p.b + sigma * draw3(g, 1) / std::sqrt(2.0);
    if (i < outliers) p.a = T * draw3(u, 3);
    pairs.push_back(p);
  }
  return pairs;
}

TEST(Sim3Ransac, RecoversAKnownTransformWithHalfOutliers) {
  const Sim3 truth = known_transform();
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto pairs = make_pairs(truth, 120, 60, 0.01, seed);
    Sim3RansacOptions options;
    options.seed = seed;
    const Sim3RansacResult r = estimate_sim3(pairs, options);
    ASSERT_TRUE(r.success) << r.message;
    const Sim3Difference d = difference(truth, r.T_a_b);
    EXPECT_LT(d.rotation_rad * 180 / std::numbers::pi, 0.2) << "seed " << seed;
    EXPECT_LT(d.log_scale, 0.005) << "seed " << seed;
    EXPECT_LT(d.translation, 0.02) << "seed " << seed;
    // Every true pair found, (almost) no outlier taken.
    int true_inliers = 0, false_inliers = 0;
    for (int i : r.inliers) (i < 60 ? false_inliers : true_inliers)++;
    EXPECT_GE(true_inliers, 57) << "seed " << seed;
    EXPECT_LE(false_inliers, 1) << "seed " << seed;
  }
}

TEST(Sim3Ransac, RejectsPairsThatShareNoTransform) {
  // All pairs unrelated: there must be no "verified" transform.
  const auto pairs = make_pairs(known_transform(), 80, 80, 0.01, 3);
  const Sim3RansacResult r = estimate_sim3(pairs, {});
  EXPECT_FALSE(r.success);
}

TEST(Sim3Ransac, TooFewPairsFailWithAReason) {
  const auto pairs = make_pairs(known_transform(), 10, 0, 0.01, 1);
  const Sim3RansacResult r = estimate_sim3(pairs, {});
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("min_inliers"), std::string::npos);
}

TEST(Sim3Ransac, CollinearPointsAreDegenerate) {
  const Sim3 truth = known_transform();
  std::vector<PointPair> pairs;
  for (int i = 0; i < 40; ++i) {
    PointPair p;
    p.b = Eigen::Vector3d(0.1 * i, 0.2 * i, 0);
    p.a = truth * p.b;
    p.sigma_a = p.sigma_b = 0.01;
    pairs.push_back(p);
  }
  const Sim3RansacResult r = estimate_sim3(pairs, {});
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.degenerate_samples, r.samples);
}

TEST(Sim3Ransac, OptionsValidateNamesTheField) {
  Sim3RansacOptions o;
  o.min_inliers = 2;
  EXPECT_NE(o.validate().find("ransac.min_inliers"), std::string::npos);
  EXPECT_EQ(Sim3RansacOptions{}.validate(), "");
}

}  // namespace
}  // namespace aploop::fleet
