#include "aploop/core/lie.hpp"

#include <gtest/gtest.h>

#include <random>

namespace aploop {
namespace {

Eigen::Vector3d random_phi(std::mt19937& rng, double max_angle) {
  std::uniform_real_distribution<double> u(-1, 1);
  // Named draws in x86-64 GCC's order (the last argument first): a call's
  // argument order is unspecified (docs/development.md, "Raspberry Pi").
  const double z = u(rng), y = u(rng), x = u(rng);
  Eigen::Vector3d axis(x, y, z);
  axis.normalize();
  return axis * std::abs(u(rng)) * max_angle;
}

TEST(So3, ExpLogRoundTripIncludingTinyAngles) {
  std::mt19937 rng(1);
  for (double scale : {1e-9, 1e-5, 0.1, 1.0, 3.0}) {
    for (int i = 0; i < 50; ++i) {
      const Eigen::Vector3d phi = random_phi(rng, scale);
      EXPECT_LT((so3::log(so3::exp(phi)) - phi).norm(), 1e-9 * std::max(1.0, phi.norm()));
      EXPECT_LT((so3::exp(phi) - so3::exp_quaternion(phi).toRotationMatrix()).norm(), 1e-12);
    }
  }
}

TEST(So3, HatIsTheCrossProduct) {
  const Eigen::Vector3d a(1, -2, 3), b(0.5, 4, -1);
  EXPECT_LT((so3::hat(a) * b - a.cross(b)).norm(), 1e-15);
}

TEST(So3, RightJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(2);
  const double h = 1e-6;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d phi = random_phi(rng, 2.5);
    const Eigen::Matrix3d R = so3::exp(phi);
    Eigen::Matrix3d numeric;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[k] = h;
      numeric.col(k) = so3::log(Eigen::Matrix3d(R.transpose() * so3::exp(phi + d))) / h;
    }
    EXPECT_LT((numeric - so3::right_jacobian(phi)).norm(), 1e-5);
    EXPECT_LT(
        (so3::right_jacobian_inverse(phi) * so3::right_jacobian(phi) - Eigen::Matrix3d::Identity())
            .norm(),
        1e-9);
    EXPECT_LT((so3::left_jacobian(phi) - R * so3::right_jacobian(phi)).norm(), 1e-9);
  }
}

TEST(Se3, ExpLogRoundTrip) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int i = 0; i < 30; ++i) {
    Vector6d xi;
    xi << u(rng), u(rng), u(rng), random_phi(rng, 2.0);
    const Eigen::Isometry3d T = se3::exp(xi);
    EXPECT_LT((se3::log(T) - xi).norm(), 1e-9);
  }
  // A pure translation stays a translation.
  Vector6d t;
  t << 1, 2, 3, 0, 0, 0;
  EXPECT_LT((se3::exp(t).translation() - Eigen::Vector3d(1, 2, 3)).norm(), 1e-15);
}

}  // namespace
}  // namespace aploop
