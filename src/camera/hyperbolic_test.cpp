// The hyperbolic mirror model: the exact inverse derived from the single
// viewpoint geometry (T_H^-1(T_H(o', d)) = o'), the mirror's reflection law,
// the equivalence with the unified model, and why the printed inverse is not
// used.
#include "aploop/camera/hyperbolic.hpp"

#include <gtest/gtest.h>

#include <random>

#include "aploop/camera/unified.hpp"

namespace aploop::camera {
namespace {

HyperbolicParams thesis_like() { return HyperbolicParams{}; }

TEST(Hyperbolic, ExactInverseRoundTripsOverTheAnnulus) {
  const HyperbolicCamera cam(thesis_like());
  const auto& p = cam.params();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(0.0, 2 * M_PI),
      radius(p.inner_radius, p.outer_radius);
  std::uniform_real_distribution<double> log_d(std::log(0.05), std::log(100.0));
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double a = angle(rng), r = radius(rng);
    const Eigen::Vector2d px(p.cx + r * std::cos(a), p.cy + r * std::sin(a));
    const double d = std::exp(log_d(rng));
    const Eigen::Vector3d o = cam.image_to_robot(px, d);
    const Projection back = cam.robot_to_image(o);
    ASSERT_TRUE(back.valid);
    worst = std::max(worst, (back.pixel - px).norm());
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(Hyperbolic, MirrorPointsObeyTheReflectionLaw) {
  // A ray heading for F1 that meets the mirror reflects into F2 (the camera):
  // checks the mirror point and e_H formulas against the geometry itself.
  const HyperbolicCamera cam(thesis_like());
  const auto& p = cam.params();
  const Eigen::Vector3d F1(0, 0, cam.epsilon()), F2(0, 0, -cam.epsilon());
  for (double r = p.inner_radius; r <= p.outer_radius; r += 13.7) {
    const Eigen::Vector2d px(p.cx + 0.6 * r, p.cy - 0.8 * r);
    const Eigen::Vector3d m = cam.mirror_point(px);
    // On the sheet z^2/a^2 - r^2/b^2 = 1.
    EXPECT_NEAR(m.z() * m.z() / (p.a * p.a) - m.head<2>().squaredNorm() / (p.b * p.b), 1.0, 1e-12);
    // Surface normal = gradient of z^2/a^2 - r^2/b^2.
    const Eigen::Vector3d n =
        Eigen::Vector3d(-2 * m.x() / (p.b * p.b), -2 * m.y() / (p.b * p.b), 2 * m.z() / (p.a * p.a))
            .normalized();
    const Eigen::Vector3d incoming = (F1 - m).normalized();  // object -> m -> (F1)
    const Eigen::Vector3d reflected = incoming - 2 * incoming.dot(n) * n;
    EXPECT_LT((reflected - (F2 - m).normalized()).norm(), 1e-12) << "r = " << r;
    // The bearing of the pixel is the direction from F1 through m.
    const Bearing b = cam.unproject(px);
    ASSERT_TRUE(b.valid);
    EXPECT_LT((b.bearing - (m - F1).normalized()).norm(), 1e-12);
  }
}

TEST(Hyperbolic, EqualsTheUnifiedModelWithXiAOverEps) {
  const HyperbolicCamera hyper(thesis_like());
  const UnifiedCamera uni(hyper.to_unified());
  EXPECT_NEAR(uni.params().xi, hyper.params().a / hyper.epsilon(), 1e-15);
  Eigen::Matrix3d R;
  R << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  int compared = 0;
  for (int i = 0; i < 5000; ++i) {
    // Named draws in x86-64 GCC's order (the last argument first): a call's
    // argument order is unspecified (docs/development.md, "Raspberry Pi").
    const double wz = g(rng), wy = g(rng), wx = g(rng);
    const Eigen::Vector3d w(wx, wy, wz);
    const Projection ph = hyper.project(w);
    if (!ph.valid) continue;
    const Projection pu = uni.project(R * w);
    ASSERT_TRUE(pu.valid);
    EXPECT_LT((ph.pixel - pu.pixel).norm(), 1e-9);
    ++compared;
  }
  EXPECT_GT(compared, 1000);
}

TEST(Hyperbolic, PrintedInverseDoesNotInvertTH) {
  // The thesis's printed T_H^-1 is not even dimensionally consistent
  // (o_rho^2 eps^2 / b^2 has units m^2 and 1 is unitless). Evaluated
  // literally it misses the true mirror radius by far more than a pixel, so
  // the library uses the derived inverse. The test pins that finding down.
  const HyperbolicCamera cam(thesis_like());
  const auto& p = cam.params();
  double worst_px = 0.0;
  for (double r = p.inner_radius; r <= p.outer_radius; r += 5.0) {
    for (double d : {0.5, 2.0, 10.0}) {
      const Eigen::Vector2d px(p.cx + r, p.cy);
      const Eigen::Vector3d o = cam.image_to_robot(px, d);
      const double printed = HyperbolicCamera::printed_inverse_radius(p, o) / p.scale;
      worst_px = std::max(worst_px, std::abs(std::abs(printed) - r));
    }
  }
  EXPECT_GT(worst_px, 10.0);
  // Scaling every length by k must scale a mirror radius by k; the printed
  // formula does not.
  HyperbolicParams q = p;
  q.a *= 10;
  q.b *= 10;
  const Eigen::Vector3d o(1.0, 0.5, 0.2);
  const double r1 = HyperbolicCamera::printed_inverse_radius(p, o);
  const double r10 = HyperbolicCamera::printed_inverse_radius(q, 10.0 * o);
  EXPECT_GT(std::abs(r10 / r1 - 10.0), 1.0);
}

TEST(Hyperbolic, CentreIsInvalidAndRaysPastTheAsymptoteMissTheMirror) {
  const HyperbolicCamera cam(thesis_like());
  EXPECT_FALSE(cam.unproject({cam.params().cx, cam.params().cy}).valid);
  // Straight up (inside the asymptotic cone) never meets the mirror.
  EXPECT_FALSE(cam.project(Eigen::Vector3d(0.01, 0.0, 1.0)).valid);
  // Below the horizon at 20 degrees: inside the annulus.
  EXPECT_TRUE(cam.project(Eigen::Vector3d(std::cos(0.35), 0.0, -std::sin(0.35))).valid);
}

}  // namespace
}  // namespace aploop::camera
