#pragma once
// Reusable invariant checks every camera model must pass (design.md):
// round trips both ways to 1e-9 over the whole valid region, analytic =
// numeric Jacobians, and finite, flagged results outside the mask.

#include <gtest/gtest.h>

#include <random>

#include "aploop/camera/camera_model.hpp"

namespace aploop::camera::testing {

struct InvariantReport {
  int valid_pixels = 0;
  int valid_rays = 0;
  double worst_pixel_roundtrip = 0.0;     ///< px
  double worst_bearing_roundtrip = 0.0;   ///< rad
  double worst_project_jacobian = 0.0;    ///< relative
  double worst_unproject_jacobian = 0.0;  ///< relative
  double max_angle_from_z = 0.0;          ///< widest valid bearing from +z [rad]
};

inline double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

/// Checks every invariant; failures are reported through gtest. `step`
/// controls the pixel grid (every `step` pixels plus a random sub-pixel offset).
inline InvariantReport check_camera_invariants(const CameraModel& cam, int step = 5,
                                               unsigned seed = 1) {
  InvariantReport rep;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  // 1. pixel -> bearing -> pixel, and the unprojection Jacobian.
  for (int v = 0; v < cam.height(); v += step) {
    for (int u = 0; u < cam.width(); u += step) {
      // Named draws in x86-64 GCC's order (the last argument first): a call's
      // argument order is unspecified (docs/development.md, "Raspberry Pi").
      const double jv = jitter(rng), ju = jitter(rng);
      const Eigen::Vector2d px(u + ju, v + jv);
      JacobianBearingPixel J;
      const Bearing b = cam.unproject(px, &J);
      EXPECT_TRUE(b.bearing.allFinite());
      EXPECT_TRUE(J.allFinite());
      if (!b.valid) {
        EXPECT_EQ(J.norm(), 0.0);
        continue;
      }
      ++rep.valid_pixels;
      EXPECT_NEAR(b.bearing.norm(), 1.0, 1e-12);
      for (double scale : {1.0, 0.01, 250.0}) {
        const Projection p = cam.project(scale * b.bearing);
        EXPECT_TRUE(p.valid) << cam.type() << " pixel " << px.transpose() << " scale " << scale;
        const double err = (p.pixel - px).norm();
        rep.worst_pixel_roundtrip = std::max(rep.worst_pixel_roundtrip, err);
        EXPECT_LT(err, 1e-9) << cam.type() << " pixel " << px.transpose();
      }
      rep.max_angle_from_z =
          std::max(rep.max_angle_from_z, std::acos(std::clamp(b.bearing.z(), -1.0, 1.0)));
      // Numeric Jacobian where both neighbours are valid.
      const double h = 1e-5;
      Eigen::Matrix<double, 3, 2> Jn;
      bool ok = true;
      for (int k = 0; k < 2; ++k) {
        Eigen::Vector2d d = Eigen::Vector2d::Zero();
        d[k] = h;
        const Bearing bp = cam.unproject(px + d), bm = cam.unproject(px - d);
        ok = ok && bp.valid && bm.valid;
        Jn.col(k) = (bp.bearing - bm.bearing) / (2 * h);
      }
      if (ok) {
        const double e = relative_error(J, Jn);
        rep.worst_unproject_jacobian = std::max(rep.worst_unproject_jacobian, e);
        EXPECT_LT(e, 1e-6) << cam.type() << " d bearing / d pixel at " << px.transpose();
      }
    }
  }
  EXPECT_GT(rep.valid_pixels, 0) << cam.type() << " has an empty valid region";
  // 2. ray -> pixel -> ray over the whole sphere, and the projection Jacobian.
  std::normal_distribution<double> gauss;
  for (int i = 0; i < 20000; ++i) {
    const double rz = gauss(rng), ry = gauss(rng), rx = gauss(rng);  // as above
    Eigen::Vector3d ray(rx, ry, rz);
    ray *= std::exp(3.0 * jitter(rng)) / ray.norm();  // any distance from 0.05 to 20
    JacobianPixelPoint J;
    const Projection p = cam.project(ray, &J);
    EXPECT_TRUE(p.pixel.allFinite());
    EXPECT_TRUE(J.allFinite());
    if (!p.valid) {
      EXPECT_EQ(J.norm(), 0.0);
      // Domains agree: an invalid ray is not the bearing of a valid pixel.
      const Bearing back = cam.unproject(p.pixel);
      EXPECT_FALSE(back.valid && (back.bearing - ray.normalized()).norm() < 1e-9)
          << cam.type() << ": invalid ray " << ray.transpose() << " unprojects to itself";
      continue;
    }
    ++rep.valid_rays;
    const Bearing b = cam.unproject(p.pixel);
    EXPECT_TRUE(b.valid) << cam.type() << " ray " << ray.transpose();
    const double err = std::acos(std::clamp(b.bearing.dot(ray.normalized()), -1.0, 1.0));
    const double err2 = (b.bearing - ray.normalized()).norm();
    rep.worst_bearing_roundtrip = std::max(rep.worst_bearing_roundtrip, std::max(err, err2));
    EXPECT_LT(err2, 1e-9) << cam.type() << " ray " << ray.transpose();
    const double h = 1e-6 * ray.norm();
    Eigen::Matrix<double, 2, 3> Jn;
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[k] = h;
      const Projection pp = cam.project(ray + d), pm = cam.project(ray - d);
      ok = ok && pp.valid && pm.valid;
      Jn.col(k) = (pp.pixel - pm.pixel) / (2 * h);
    }
    if (ok) {
      // Scale invariance: the Jacobian annihilates the ray itself.
      EXPECT_LT((J * ray).norm(), 1e-6 * std::max(1.0, J.norm() * ray.norm()));
      const double e = relative_error(J, Jn);
      rep.worst_project_jacobian = std::max(rep.worst_project_jacobian, e);
      EXPECT_LT(e, 1e-5) << cam.type() << " d pixel / d point at " << ray.transpose();
    }
  }
  EXPECT_GT(rep.valid_rays, 0);
  // 3. Degenerate inputs never produce NaN or a valid flag.
  for (const Eigen::Vector3d& bad : {Eigen::Vector3d::Zero().eval(), Eigen::Vector3d(NAN, 0, 1),
                                     Eigen::Vector3d(INFINITY, 0, 1)}) {
    JacobianPixelPoint J;
    const Projection p = cam.project(bad, &J);
    EXPECT_FALSE(p.valid);
    EXPECT_TRUE(p.pixel.allFinite());
    EXPECT_TRUE(J.allFinite());
  }
  for (const Eigen::Vector2d& bad : {Eigen::Vector2d(NAN, 1), Eigen::Vector2d(-1, -1),
                                     Eigen::Vector2d(cam.width() + 1.0, 0.0)}) {
    const Bearing b = cam.unproject(bad);
    EXPECT_FALSE(b.valid);
    EXPECT_TRUE(b.bearing.allFinite());
  }
  return rep;
}

}  // namespace aploop::camera::testing
