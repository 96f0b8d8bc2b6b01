#include "aploop/core/direction_set.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "aploop/core/error.hpp"

namespace aploop {
namespace {

std::size_t brute_nearest(const SphereLattice& l, const Eigen::Vector3d& q) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < l.size(); ++i)
    if (l.direction(i).dot(q) > l.direction(best).dot(q)) best = i;
  return best;
}

TEST(SphereLattice, PointsAreUnitDeterministicAndEqualAreaInZ) {
  const auto& l = SphereLattice::get(kDefaultDirectionCount);
  ASSERT_EQ(l.size(), 10000u);
  EXPECT_EQ(&l, &SphereLattice::get(10000));
  const SphereLattice again(10000);
  for (std::size_t i = 0; i < l.size(); ++i) {
    EXPECT_NEAR(l.direction(i).norm(), 1.0, 1e-12);
    EXPECT_EQ(l.direction(i), again.direction(i));
  }
  // Equal area: any z band [a, b] holds N (b - a) / 2 points, up to one.
  std::size_t band = 0;
  for (const auto& d : l.directions()) band += (d.z() > -0.3 && d.z() <= 0.5) ? 1 : 0;
  EXPECT_NEAR(static_cast<double>(band), 10000 * 0.8 / 2, 1.0);
}

TEST(SphereLattice, NearestMatchesALinearScan) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (const std::size_t n : {1u, 2u, 7u, 100u, 10000u, 20001u}) {
    const auto& l = SphereLattice::get(n);
    for (int k = 0; k < 400; ++k) {
      // Named draws in x86-64 GCC's order (the last argument first): a call's
      // argument order is unspecified (docs/development.md, "Raspberry Pi").
      const double qz = g(rng), qy = g(rng), qx = g(rng);
      const Eigen::Vector3d q(qx, qy, qz);
      EXPECT_EQ(l.nearest(q), brute_nearest(l, q.normalized())) << "n=" << n;
    }
    // The poles, the seam phi = 0 and the lattice points themselves.
    for (const Eigen::Vector3d& q : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1),
                                     Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, -1e-12, 0.1)}) {
      EXPECT_EQ(l.nearest(q), brute_nearest(l, q.normalized())) << "n=" << n;
    }
    for (std::size_t i = 0; i < l.size(); i += 1 + l.size() / 50)
      EXPECT_EQ(l.nearest(l.direction(i)), i);
  }
  EXPECT_THROW((void)SphereLattice::get(10).nearest(Eigen::Vector3d::Zero()), Error);
  EXPECT_THROW((void)SphereLattice::get(0), Error);
}

TEST(DirectionSet, HalfSphereIsExactlyHalfAndHasTheAxisAsCentre) {
  const auto up = DirectionSet::cap(10000, Eigen::Vector3d::UnitZ(), std::numbers::pi / 2);
  EXPECT_EQ(up.count(), 5000u);
  EXPECT_DOUBLE_EQ(up.fraction(), 0.5);
  ASSERT_TRUE(up.centre().has_value());
  EXPECT_LT(angular_distance(*up.centre(), Eigen::Vector3d::UnitZ()), 1e-3);
  EXPECT_TRUE(up.contains(Eigen::Vector3d(0.3, 0.2, 1)));
  EXPECT_FALSE(up.contains(Eigen::Vector3d(0.3, 0.2, -1)));
  const auto down = ~up;
  EXPECT_EQ(down.count(), 5000u);
  EXPECT_EQ((up | down).count(), 10000u);
  EXPECT_TRUE((up & down).empty());
  EXPECT_DOUBLE_EQ(iou(up, down), 0.0);
  EXPECT_DOUBLE_EQ(iou(up, up), 1.0);
  EXPECT_FALSE(DirectionSet(10000, true).centre().has_value());
  EXPECT_FALSE(DirectionSet(10000).centre().has_value());
  EXPECT_DOUBLE_EQ(iou(DirectionSet(10), DirectionSet(10)), 1.0);
}

TEST(DirectionSet, CapAreaAndSetAlgebra) {
  // A cap of angle a covers (1 - cos a) / 2 of the sphere.
  const double a = 0.6;
  const auto c = DirectionSet::cap(10000, Eigen::Vector3d(1, 1, 0), a);
  EXPECT_NEAR(c.fraction(), (1 - std::cos(a)) / 2, 3e-3);
  const auto east = DirectionSet::cap(10000, Eigen::Vector3d::UnitX(), std::numbers::pi / 2);
  const auto up = DirectionSet::cap(10000, Eigen::Vector3d::UnitZ(), std::numbers::pi / 2);
  const auto quarter = east & up;
  EXPECT_NEAR(quarter.fraction(), 0.25, 2e-3);
  EXPECT_TRUE(quarter.is_subset_of(up));
  EXPECT_FALSE(up.is_subset_of(quarter));
  EXPECT_EQ((up - east).count() + quarter.count(), up.count());
  EXPECT_EQ((up ^ east).count(), (up | east).count() - quarter.count());
  EXPECT_NEAR(iou(quarter, up), 0.5, 4e-3);
  EXPECT_LT(angular_distance(*quarter.centre(), Eigen::Vector3d(1, 0, 1)), 0.01);
  EXPECT_THROW((void)(up | DirectionSet(100)), Error);
}

TEST(DirectionSet, AngularDistance) {
  EXPECT_DOUBLE_EQ(angular_distance(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()),
                   std::numbers::pi / 2);
  EXPECT_NEAR(angular_distance(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 1e-9, 0)), 1e-9, 1e-20);
  EXPECT_DOUBLE_EQ(angular_distance(Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(-1, 0, 0)),
                   std::numbers::pi);
}

TEST(DirectionSet, TextRoundTripAndFormat) {
  for (const std::size_t n : {1u, 3u, 4u, 63u, 64u, 65u, 10000u}) {
    std::mt19937 rng(static_cast<unsigned>(n));
    DirectionSet s(n);
    for (std::size_t i = 0; i < n; ++i) s.set(i, rng() % 3 == 0);
    const auto text = s.to_text();
    EXPECT_EQ(text.size(),
              std::string("fibonacci:").size() + std::to_string(n).size() + 1 + (n + 3) / 4);
    EXPECT_EQ(parse_direction_set(text), s);
    EXPECT_EQ(DirectionSet(n, true).to_text().size(), text.size());
  }
  DirectionSet s(6);
  s.set(0);
  s.set(5);
  EXPECT_EQ(s.to_text(), "fibonacci:6:12");  // digit 0: bit 0; digit 1: bit 1 (direction 5)
  EXPECT_EQ(parse_direction_set("fibonacci:6:12"), s);
  EXPECT_EQ(parse_direction_set("fibonacci:8:AF").count(), 6u);
}

TEST(DirectionSet, ParserRejectsBadInputWithAClearMessage) {
  const auto message = [](std::string_view text) {
    try {
      (void)parse_direction_set(text, "truth.json: access[3]");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("").find("must start with 'fibonacci:<N>:'"), std::string::npos);
  EXPECT_NE(message("fib:6:12").find("truth.json: access[3]"), std::string::npos);
  EXPECT_NE(message("fibonacci::12").find("direction count"), std::string::npos);
  EXPECT_NE(message("fibonacci:6x:12").find("not a number"), std::string::npos);
  EXPECT_NE(message("fibonacci:0:").find("must be in [1,"), std::string::npos);
  EXPECT_NE(message("fibonacci:99999999:").find("must be in [1,"), std::string::npos);
  EXPECT_NE(message("fibonacci:1234567890:").find("too long"), std::string::npos);
  EXPECT_NE(message("fibonacci:6:1").find("1 hex digits for N = 6: must be 2"), std::string::npos);
  EXPECT_NE(message("fibonacci:6:123").find("must be 2"), std::string::npos);
  EXPECT_NE(message("fibonacci:6:1g").find("not a hex digit"), std::string::npos);
  EXPECT_NE(message("fibonacci:6:1 ").find("not a hex digit"), std::string::npos);
  EXPECT_NE(message("fibonacci:6:14").find("past direction N - 1"), std::string::npos);
}

}  // namespace
}  // namespace aploop
