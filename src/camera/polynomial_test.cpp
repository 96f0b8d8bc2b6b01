// Polynomial (OCamCalib) model: agreement with OCamCalib's own cam2world and
// world2cam (reimplemented here literally from ocam_functions.c, Scaramuzza
// 2006), and the inverse-polynomial fit.
#include "aploop/camera/polynomial.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "aploop/camera/catalog.hpp"

namespace aploop::camera {
namespace {

// ocam_functions.c cam2world: point2D = (row, col).
Eigen::Vector3d ocam_cam2world(const PolynomialParams& m, double row, double col) {
  const double invdet = 1 / (m.c - m.d * m.e);
  const double xp = invdet * ((row - m.xc) - m.d * (col - m.yc));
  const double yp = invdet * (-m.e * (row - m.xc) + m.c * (col - m.yc));
  const double r = std::sqrt(xp * xp + yp * yp);
  double zp = m.pol[0], r_i = 1;
  for (std::size_t i = 1; i < m.pol.size(); ++i) {
    r_i *= r;
    zp += r_i * m.pol[i];
  }
  return Eigen::Vector3d(xp, yp, zp).normalized();
}

// ocam_functions.c world2cam: returns (row, col).
Eigen::Vector2d ocam_world2cam(const PolynomialParams& m, const Eigen::Vector3d& p) {
  const double norm = std::sqrt(p.x() * p.x() + p.y() * p.y());
  const double theta = std::atan(p.z() / norm);
  double rho = m.invpol[0], t_i = 1;
  for (std::size_t i = 1; i < m.invpol.size(); ++i) {
    t_i *= theta;
    rho += t_i * m.invpol[i];
  }
  const double x = p.x() / norm * rho, y = p.y() / norm * rho;
  return {x * m.c + y * m.d + m.xc, x * m.e + y + m.yc};
}

PolynomialParams skewed() {
  PolynomialParams p;
  p.pol = {-70.2558, 0.0, 5.4332e-4, 2.1029e-5, -8.5431e-9};
  p.xc = 237.25;
  p.yc = 322.75;
  p.c = 0.998;
  p.d = 0.002;
  p.e = 0.001;
  return p;
}

TEST(Polynomial, UnprojectMatchesOcamCam2World) {
  const PolynomialCamera cam(skewed());
  for (double row = 10; row < 470; row += 23) {
    for (double col = 10; col < 630; col += 29) {
      const Bearing b = cam.unproject({col, row});
      if (!b.valid) continue;
      EXPECT_LT((b.bearing - ocam_cam2world(cam.params(), row, col)).norm(), 1e-14);
    }
  }
}

TEST(Polynomial, ProjectMatchesOcamWorld2CamToTheFitTolerance) {
  const PolynomialCamera cam(skewed());
  int compared = 0;
  double worst = 0;
  for (double el = -1.2; el < 0.7; el += 0.05) {
    for (double az = 0; az < 6.28; az += 0.3) {
      const Eigen::Vector3d p(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
      const Projection pr = cam.project(p);
      if (!pr.valid) continue;
      const Eigen::Vector2d rc = ocam_world2cam(cam.params(), p);
      worst = std::max(worst, (Eigen::Vector2d(pr.pixel.y(), pr.pixel.x()) - rc).norm());
      ++compared;
    }
  }
  EXPECT_GT(compared, 500);
  EXPECT_LT(worst, 0.011);  // OCamCalib's fit is good to ~0.01 px; ours is exact
  EXPECT_GT(worst, 1e-9);   // ...and the fit alone is not exact
}

TEST(Polynomial, InverseFitHonoursItsTolerance) {
  const auto pol = skewed().pol;
  for (double tol : {0.5, 0.01, 0.001}) {
    const auto inv = fit_inverse_polynomial(pol, 240.0, tol);
    double worst = 0;
    for (double rho = 0; rho <= 240; rho += 0.7) {
      double f = pol[0], t = 1;
      for (std::size_t i = 1; i < pol.size(); ++i) f += (t *= rho) * pol[i];
      const double theta = std::atan2(f, rho);
      double r = 0, tt = 1;
      for (double c : inv) {
        r += c * tt;
        tt *= theta;
      }
      worst = std::max(worst, std::abs(r - rho));
    }
    EXPECT_LT(worst, tol * 1.05) << tol;
  }
}

TEST(Polynomial, DefaultUzhLikeCalibration) {
  const MountedCamera cam = make_camera("poly640");
  const auto& poly = dynamic_cast<const PolynomialCamera&>(*cam.model);
  EXPECT_EQ(poly.width(), 640);
  EXPECT_EQ(poly.height(), 480);
  EXPECT_DOUBLE_EQ(poly.params().pol[0], -70.2558);
  EXPECT_DOUBLE_EQ(poly.params().pol[4], -8.5431e-9);
  // The image centre looks straight down the mirror axis.
  const Bearing b = poly.unproject({319.5, 239.5 + 1e-9});
  EXPECT_FALSE(b.valid);                // masked: the camera's own reflection
  EXPECT_GT(poly.max_radius(), 235.0);  // monotone over the whole annulus
}

}  // namespace
}  // namespace aploop::camera
