// Two-view initialisation and the depth filter on synthetic geometry.
#include <gtest/gtest.h>

#include <random>

#include "aploop/core/lie.hpp"
#include "aploop/vo/depth_filter.hpp"
#include "aploop/vo/two_view_init.hpp"
#include "test_pose.hpp"

namespace aploop::vo {
namespace {

struct Scene {
  std::vector<Eigen::Vector3d> first, second;
  std::vector<double> depth;  // along the first bearing
};

using testing::pose_of;

// Points all around the camera (an omnidirectional view), 1..6 m away.
Scene make_scene(const Eigen::Isometry3d& second_pose, double noise_rad, unsigned seed,
                 int n = 200) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(1.0, 6.0);
  Scene s;
  for (int i = 0; i < n; ++i) {
    // Named draws in x86-64 GCC's order (the last argument first): a call's
    // argument order is unspecified (docs/development.md, "Raspberry Pi").
    const double dz = 0.5 * g(rng), dy = g(rng), dx = g(rng);
    Eigen::Vector3d dir(dx, dy, dz);
    dir.normalize();
    const double d = u(rng);
    const Eigen::Vector3d p = d * dir;
    const auto noisy = [&](Eigen::Vector3d b) {
      const double nz = g(rng), ny = g(rng), nx = g(rng);  // as above
      b += noise_rad * Eigen::Vector3d(nx, ny, nz);
      return b.normalized();
    };
    s.first.push_back(noisy(dir));
    s.second.push_back(noisy((second_pose.inverse() * p).normalized()));
    s.depth.push_back(d);
  }
  return s;
}

TEST(TwoView, RecoversRelativePoseAndDepthsDespiteOutliers) {
  const Eigen::Isometry3d truth = pose_of({0.02, -0.05, 0.3}, {0.25, 0.1, -0.05});
  Scene s = make_scene(truth, 0.001, 1);
  // 20 % outliers: random second bearings.
  std::mt19937 rng(2);
  std::normal_distribution<double> g(0.0, 1.0);
  for (std::size_t i = 0; i < s.second.size(); i += 5) {
    // Named draws in x86-64 GCC's order (the last argument first): a call's
    // argument order is unspecified (docs/development.md, "Raspberry Pi").
    const double z = g(rng), y = g(rng), x = g(rng);
    s.second[i] = Eigen::Vector3d(x, y, z).normalized();
  }
  const auto r = solve_two_view(s.first, s.second, {});
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_LT(so3::log(r.T_first_second.linear().transpose() * truth.linear()).norm(), 0.005);
  const double angle =
      std::acos(r.T_first_second.translation().dot(truth.translation().normalized()));
  EXPECT_LT(angle, 0.03);
  // Depths in baseline units: times |t| they are metric.
  const double scale = truth.translation().norm();
  double rel = 0;
  int count = 0, outliers_accepted = 0;
  for (std::size_t i = 0; i < s.first.size(); ++i) {
    if (!r.inlier[i]) continue;
    if (i % 5 == 0)
      ++outliers_accepted;
    else {
      rel += std::abs(r.depth[i] * scale - s.depth[i]) / s.depth[i];
      ++count;
    }
  }
  EXPECT_GT(count, 140);
  EXPECT_LT(rel / count, 0.05);
  EXPECT_LE(outliers_accepted, 2);
}

TEST(TwoView, PureRotationIsRefusedForLackOfParallax) {
  const Eigen::Isometry3d rotation_only = pose_of({0.0, 0.0, 0.4}, Eigen::Vector3d::Zero());
  const Scene s = make_scene(rotation_only, 0.0005, 3);
  const auto r = solve_two_view(s.first, s.second, {});
  EXPECT_FALSE(r.ok);
}

TEST(TwoView, TooFewCorrespondences) {
  const Scene s = make_scene(pose_of({0, 0, 0}, {0.3, 0, 0}), 0.0, 4, 10);
  const auto r = solve_two_view(s.first, s.second, {});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("correspondences"), std::string::npos);
}

TEST(DepthFilter, TriangulatesAKnownPointWithSensibleUncertainty) {
  DepthFilter filter({});
  const Eigen::Isometry3d a = Eigen::Isometry3d::Identity(),
                          b = pose_of({0, 0, 0.1}, {0.3, 0.0, 0.0});
  const Eigen::Vector3d p(1.0, 2.0, 0.5);
  const auto tri = filter.triangulate(a, p.normalized(), b, (b.inverse() * p).normalized());
  ASSERT_TRUE(tri);
  EXPECT_NEAR(1.0 / tri->rho, p.norm(), 1e-9);
  EXPECT_GT(tri->variance, 0.0);
  EXPECT_LT(std::sqrt(tri->variance), 0.1 * tri->rho);
  // Rays that meet behind the camera or are parallel give nothing.
  EXPECT_FALSE(filter.triangulate(a, p.normalized(), b, -(b.inverse() * p).normalized()));
  EXPECT_FALSE(
      filter.triangulate(a, p.normalized(), Eigen::Isometry3d::Identity(), p.normalized()));
}

TEST(DepthFilter, FusesConsistentMeasurementsAndDropsPersistentOutliers) {
  DepthFilter filter({});
  DepthEstimate e;
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 0.02);
  int fused = 0;
  for (int i = 0; i < 30; ++i) {
    fused += filter.fuse(e, 0.5 + g(rng), 0.02 * 0.02) == DepthUpdate::fused ? 1 : 0;
  }
  // A 3-sigma gate passes 99.7 % of consistent measurements.
  EXPECT_GE(fused, 29);
  EXPECT_NEAR(e.rho, 0.5, 0.015);
  EXPECT_NEAR(std::sqrt(e.variance), 0.02 / std::sqrt(static_cast<double>(fused)), 1e-3);
  EXPECT_TRUE(filter.converged(e));
  EXPECT_EQ(filter.fuse(e, 2.0, 1e-4), DepthUpdate::gated);
  EXPECT_EQ(filter.fuse(e, 2.0, 1e-4), DepthUpdate::gated);
  EXPECT_EQ(filter.fuse(e, 2.0, 1e-4), DepthUpdate::outlier);
  DepthEstimate fresh;
  EXPECT_NE(filter.fuse(fresh, std::nan(""), 1.0), DepthUpdate::fused);
  EXPECT_FALSE(fresh.initialised());
}

}  // namespace
}  // namespace aploop::vo
