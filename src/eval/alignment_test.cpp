#include "aploop/eval/alignment.hpp"

#include <gtest/gtest.h>

#include <random>

#include "aploop/core/error.hpp"

namespace aploop::eval {
namespace {

Points random_points(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-5, 5);
  Points p;
  for (int i = 0; i < n; ++i) {
    // Named draws in x86-64 GCC's order (the last argument first): a call's
    // argument order is unspecified (docs/development.md, "Raspberry Pi").
    const double z = 0.3 * u(rng), y = u(rng), x = u(rng);
    p.emplace_back(x, y, z);
  }
  return p;
}

Points apply(const Points& src, const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double s) {
  Points out;
  for (const auto& p : src) out.push_back(s * R * p + t);
  return out;
}

const Eigen::Matrix3d kR = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(-0.3, Eigen::Vector3d(1, 1, 0).normalized()))
                               .toRotationMatrix();
const Eigen::Vector3d kT(1.5, -2.0, 0.25);

TEST(Umeyama, RecoversAKnownRigidMotion) {
  const Points src = random_points(50, 1);
  const Similarity s = align(src, apply(src, kR, kT, 1.0), Alignment::se3);
  EXPECT_TRUE(s.rotation.isApprox(kR, 1e-12));
  EXPECT_LT((s.translation - kT).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(s.scale, 1.0);
}

TEST(Umeyama, RecoversAKnownSimilarity) {
  const Points src = random_points(50, 2);
  const Similarity s = align(src, apply(src, kR, kT, 3.25), Alignment::sim3);
  EXPECT_NEAR(s.scale, 3.25, 1e-12);
  EXPECT_TRUE(s.rotation.isApprox(kR, 1e-12));
  EXPECT_LT((s.translation - kT).norm(), 1e-11);
  // SE(3) cannot explain a scale change: it keeps scale 1.
  EXPECT_DOUBLE_EQ(align(src, apply(src, kR, kT, 3.25), Alignment::se3).scale, 1.0);
}

TEST(Umeyama, NeverReturnsAReflection) {
  Points src = random_points(30, 3), dst;
  for (const auto& p : src) dst.emplace_back(-p.x(), p.y(), p.z());  // mirrored
  const Similarity s = align(src, dst, Alignment::se3);
  EXPECT_NEAR(s.rotation.determinant(), 1.0, 1e-12);
}

TEST(PosYaw, RecoversYawAndTranslationButNotRoll) {
  const Points src = random_points(40, 4);
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(-2.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Similarity s = align(src, apply(src, Rz, kT, 1.0), Alignment::posyaw);
  EXPECT_TRUE(s.rotation.isApprox(Rz, 1e-12));
  EXPECT_LT((s.translation - kT).norm(), 1e-12);
  // With a roll in the data the 4-DoF alignment stays a pure yaw.
  const Similarity r = align(src, apply(src, kR, kT, 1.0), Alignment::posyaw);
  EXPECT_NEAR(r.rotation(2, 2), 1.0, 1e-12);
}

TEST(Align, RejectsTooFewOrDegeneratePoints) {
  EXPECT_THROW(align(random_points(2, 5), random_points(2, 6), Alignment::se3), Error);
  const Points same(10, Eigen::Vector3d(1, 2, 3));
  EXPECT_THROW(align(same, random_points(10, 7), Alignment::sim3), Error);
  // SE(3) of a hovering estimate: identity rotation, means matched.
  const Points there(10, Eigen::Vector3d(4, 5, 6));
  const Similarity h = align(same, there, Alignment::se3);
  EXPECT_TRUE(h.rotation.isIdentity());
  EXPECT_EQ(h.translation, Eigen::Vector3d(3, 3, 3));
  EXPECT_THROW(parse_alignment("affine"), Error);
  EXPECT_EQ(parse_alignment("posyaw"), Alignment::posyaw);
}

}  // namespace
}  // namespace aploop::eval
