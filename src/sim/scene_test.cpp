// Ray-scene intersection against known distances and a brute-force check of
// the BVH; texture filtering and tiling.
#include "aploop/sim/scene.hpp"

#include <gtest/gtest.h>

#include <random>

#include "aploop/core/error.hpp"
#include "aploop/sim/scene_catalog.hpp"

namespace aploop::sim {
namespace {

Scene simple_scene() {
  Scene s;
  s.add_material({nullptr, 1.0, 0.5});
  s.boxes.push_back({{2, -1, 0}, {3, 1, 2}, 0});
  s.cylinders.push_back({{-5, 0}, 1.0, 0.0, 2.0, 0});
  s.ground_material = 0;
  s.ceiling_height = 4.0;
  s.build();
  return s;
}

TEST(Scene, KnownIntersections) {
  const Scene s = simple_scene();
  const Eigen::Vector3d o(0, 0, 1);
  auto box = s.intersect(o, Eigen::Vector3d::UnitX());
  ASSERT_TRUE(box);
  EXPECT_NEAR(box->t, 2.0, 1e-12);
  EXPECT_EQ(box->normal, Eigen::Vector3d(-1, 0, 0));
  auto cyl = s.intersect(o, -Eigen::Vector3d::UnitX());
  ASSERT_TRUE(cyl);
  EXPECT_NEAR(cyl->t, 4.0, 1e-12);
  EXPECT_LT((cyl->normal - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
  auto ground = s.intersect(o, Eigen::Vector3d(0, 0.6, -0.8));
  ASSERT_TRUE(ground);
  EXPECT_NEAR(ground->t, 1.25, 1e-12);
  auto ceiling = s.intersect(o, Eigen::Vector3d(0, 0, 1));
  ASSERT_TRUE(ceiling);
  EXPECT_NEAR(ceiling->t, 3.0, 1e-12);
  // Cylinder cap from above, box top from above.
  auto cap = s.intersect({-5, 0.5, 3.0}, -Eigen::Vector3d::UnitZ());
  ASSERT_TRUE(cap);
  EXPECT_NEAR(cap->t, 1.0, 1e-12);
  auto top = s.intersect({2.5, 0, 3.5}, -Eigen::Vector3d::UnitZ());
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->t, 1.5, 1e-12);
  // Nothing above the ceiling-less half space.
  Scene open = s;
  open.ceiling_height.reset();
  open.build();
  EXPECT_FALSE(open.intersect(o, Eigen::Vector3d(0, 0.1, 1).normalized()));
}

TEST(Scene, BvhAgreesWithBruteForce) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-50, 50), sz(0.5, 6), h(1, 20);
  Scene all;
  all.add_material({nullptr, 1.0, 1.0});
  for (int i = 0; i < 150; ++i) {
    // Named draws in x86-64 GCC's order (the last argument first): a call's
    // argument order is unspecified (docs/development.md, "Raspberry Pi").
    const double ly = u(rng), lx = u(rng);
    const Eigen::Vector3d lo(lx, ly, 0);
    const double bz = h(rng), by = sz(rng), bx = sz(rng);
    all.boxes.push_back({lo, lo + Eigen::Vector3d(bx, by, bz), 0});
    all.cylinders.push_back({{u(rng), u(rng)}, 0.5 * sz(rng), 0.0, h(rng), 0});
  }
  all.build();
  std::uniform_real_distribution<double> dir(-1, 1);
  int hits = 0;
  for (int r = 0; r < 400; ++r) {
    const double oy = u(rng), ox = u(rng);  // in x86-64's order, as above
    const Eigen::Vector3d o(ox, oy, 5.0);
    const double dz = 0.3 * dir(rng), dy = dir(rng), dx = dir(rng);
    const Eigen::Vector3d d = Eigen::Vector3d(dx, dy, dz).normalized();
    double best = 1e300;
    for (const auto& b : all.boxes) {
      Scene one;
      one.add_material({nullptr, 1.0, 1.0});
      one.boxes.push_back(b);
      one.build();
      if (auto hit = one.intersect(o, d)) best = std::min(best, hit->t);
    }
    for (const auto& c : all.cylinders) {
      Scene one;
      one.add_material({nullptr, 1.0, 1.0});
      one.cylinders.push_back(c);
      one.build();
      if (auto hit = one.intersect(o, d)) best = std::min(best, hit->t);
    }
    const auto hit = all.intersect(o, d);
    ASSERT_EQ(hit.has_value(), best < 1e300) << r;
    if (hit) {
      EXPECT_NEAR(hit->t, best, 1e-9);
      ++hits;
    }
  }
  EXPECT_GT(hits, 100);
}

TEST(Scene, RejectsBrokenObjects) {
  Scene s;
  s.add_material({nullptr, 1.0, 1.0});
  s.boxes.push_back({{0, 0, 0}, {0, 1, 1}, 0});
  EXPECT_THROW(s.build(), Error);
  Scene t;
  t.boxes.push_back({{0, 0, 0}, {1, 1, 1}, 3});
  EXPECT_THROW(t.build(), Error);
  Scene u;
  EXPECT_THROW(u.intersect({0, 0, 0}, {1, 0, 0}), InternalError);  // not built: our bug
}

TEST(Texture, FilteringKeepsConstantsAndTilesSeamlessly) {
  const Texture flat(cv::Mat(64, 64, CV_8U, cv::Scalar(128)));
  for (double fp : {0.5, 1.0, 3.0, 40.0})
    EXPECT_NEAR(flat.sample(17.3, -5.2, fp), 128.0 / 255.0, 1e-5);
  cv::Mat ramp(64, 64, CV_8U);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) ramp.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(4 * x);
  const Texture t(ramp);
  // Mirrored repeat: continuous across the tile border.
  EXPECT_NEAR(t.sample(63.99, 10, 1), t.sample(64.01, 10, 1), 0.01);
  EXPECT_NEAR(t.sample(0.01, 10, 1), t.sample(-0.01, 10, 1), 0.01);
  // Anti-aliasing: a one-texel checkerboard seen with a 4-texel footprint is
  // grey, while the point sample is black or white.
  cv::Mat checker(64, 64, CV_8U);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) checker.at<std::uint8_t>(y, x) = ((x + y) % 2) * 255;
  const Texture c(checker);
  EXPECT_GT(std::abs(c.sample(10.5, 20.5, 1.0) - 0.5), 0.45);
  for (double u = 3.3; u < 60; u += 7.1) EXPECT_NEAR(c.sample(u, 20.5, 4.0), 0.5, 0.05) << u;
}

TEST(Texture, ScenesUsePackagedPhotographs) {
  const bool photos = std::filesystem::exists(default_photo_dir() / "baboon.jpg");
  const auto spec = make_scene("indoor", Preset::kShort, 1);
  EXPECT_EQ(spec.used_procedural_fallback, !photos);
  EXPECT_GT(spec.scene.object_count(), 15u);
  const auto city = make_scene("urban-canyon", Preset::kShort, 1);
  EXPECT_GT(city.scene.object_count(), 100u);
  // No building stands in the street the drone flies along.
  const FlightTrajectory traj(city.design, city.design_duration);
  for (double t = 0; t < traj.duration(); t += 0.5) {
    const Eigen::Vector3d p = traj.position(t);
    for (const auto& b : city.scene.boxes) {
      const bool inside =
          (p.array() >= b.min.array() - 2.0).all() && (p.array() <= b.max.array() + 2.0).all();
      ASSERT_FALSE(inside) << "t = " << t;
    }
  }
}

}  // namespace
}  // namespace aploop::sim
