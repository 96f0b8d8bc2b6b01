// Every camera model passes the same invariants (camera_invariants.hpp):
// the catalog cameras plus variants that exercise distortion, affine terms,
// xi > 1 and wide fisheye lenses.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "aploop/camera/catalog.hpp"
#include "aploop/camera/equidistant.hpp"
#include "aploop/camera/hyperbolic.hpp"
#include "aploop/camera/pinhole.hpp"
#include "aploop/camera/polynomial.hpp"
#include "aploop/camera/unified.hpp"
#include "aploop/core/error.hpp"
#include "camera_invariants.hpp"

namespace aploop::camera {
namespace {

using testing::check_camera_invariants;

class CatalogCameraTest : public ::testing::TestWithParam<std::string> {};

TEST_P(CatalogCameraTest, PassesInvariants) {
  const MountedCamera cam = make_camera(GetParam());
  const auto rep = check_camera_invariants(*cam.model, 6);
  RecordProperty("worst_pixel_roundtrip", std::to_string(rep.worst_pixel_roundtrip));
  EXPECT_GT(rep.valid_pixels, 1000);
  // The mounting is a proper rigid transform.
  EXPECT_NEAR(cam.T_body_cam.linear().determinant(), 1.0, 1e-12);
  EXPECT_TRUE((cam.T_body_cam.linear().transpose() * cam.T_body_cam.linear())
                  .isApprox(Eigen::Matrix3d::Identity(), 1e-12));
}

TEST_P(CatalogCameraTest, MaskMatchesUnprojectValidity) {
  const MountedCamera cam = make_camera(GetParam());
  const cv::Mat mask = cam.model->mask();
  ASSERT_EQ(mask.rows, cam.model->height());
  ASSERT_EQ(mask.cols, cam.model->width());
  int valid = 0;
  for (int v = 0; v < mask.rows; v += 3) {
    for (int u = 0; u < mask.cols; u += 3) {
      const bool m = mask.at<std::uint8_t>(v, u) == 255;
      EXPECT_EQ(m, cam.model->unproject({u, v}).valid);
      valid += m;
    }
  }
  EXPECT_GT(valid, 0);
}

INSTANTIATE_TEST_SUITE_P(AllCatalog, CatalogCameraTest, ::testing::ValuesIn(camera_names()));

TEST(CameraProperties, CatadioptricCamerasSeeAboveAndBelowTheHorizon) {
  // The mirror annulus covers elevations on both sides of the horizon: the
  // bearings span more than 90 degrees from the mirror axis (-z sees the camera).
  for (const char* name : {"cata480", "poly640"}) {
    const MountedCamera cam = make_camera(name);
    const auto rep = check_camera_invariants(*cam.model, 12);
    EXPECT_GT(rep.max_angle_from_z, 0.0);
    double lowest = 1.0, highest = -1.0;
    for (int u = 0; u < cam.model->width(); u += 2) {
      const auto b = cam.model->unproject({u, cam.model->height() / 2.0 - 0.5});
      if (!b.valid) continue;
      lowest = std::min(lowest, b.bearing.z());
      highest = std::max(highest, b.bearing.z());
    }
    EXPECT_LT(lowest, -0.5) << name;  // more than 30 degrees below the horizon
    EXPECT_GT(highest, 0.3) << name;  // more than 17 degrees above
  }
}

TEST(CameraProperties, UnifiedWithDistortionAndWideMirror) {
  // xi > 1 (Mei 2007): rays more than 90 degrees from the axis are valid and
  // round-trip, which cv::omnidir::undistortPoints cannot do.
  UnifiedParams p;
  p.xi = 1.6;
  p.fx = 420;
  p.fy = 410;
  p.skew = 0.7;
  p.cx = 322.1;
  p.cy = 241.7;
  p.k1 = -0.21;
  p.k2 = 0.04;
  p.p1 = 1e-3;
  p.p2 = -5e-4;
  p.width = 640;
  p.height = 480;
  UnifiedCamera cam(p);
  const auto rep = check_camera_invariants(cam, 5);
  EXPECT_GT(rep.valid_pixels, 1000);
  const Eigen::Vector3d behind(0.5, 0.2, -0.3);  // 115 degrees from +z
  const Projection pr = cam.project(behind);
  if (pr.valid) {
    const Bearing b = cam.unproject(pr.pixel);
    ASSERT_TRUE(b.valid);
    EXPECT_LT((b.bearing - behind.normalized()).norm(), 1e-9);
    EXPECT_LT(b.bearing.z(), 0.0);
  }
  // The lifting limit z > -1/xi is the domain boundary.
  EXPECT_FALSE(cam.project(Eigen::Vector3d(0.1, 0.0, -1.0)).valid);
}

TEST(CameraProperties, UnifiedBeyondHemisphereRoundTrips) {
  UnifiedParams p;
  p.xi = 1.2;
  p.fx = p.fy = 150;
  p.width = p.height = 1200;
  p.cx = p.cy = 599.5;
  UnifiedCamera cam(p);
  check_camera_invariants(cam, 20);
  const Eigen::Vector3d behind = Eigen::Vector3d(std::sin(2.2), 0.0, std::cos(2.2));  // 126 deg
  const Projection pr = cam.project(behind);
  ASSERT_TRUE(pr.valid);
  const Bearing b = cam.unproject(pr.pixel);
  ASSERT_TRUE(b.valid);
  EXPECT_LT((b.bearing - behind).norm(), 1e-9);
}

TEST(CameraProperties, PolynomialWithAffineTerms) {
  PolynomialParams p;
  p.pol = {-70.2558, 0.0, 5.4332e-4, 2.1029e-5, -8.5431e-9};
  p.xc = 243.2;
  p.yc = 316.8;
  p.c = 1.002;
  p.d = 0.0015;
  p.e = -0.0011;
  PolynomialCamera cam(p);
  cam.set_annulus(Annulus{{316.8, 243.2}, 30.0, 238.0});
  const auto rep = check_camera_invariants(cam, 5);
  EXPECT_GT(rep.valid_pixels, 3000);
}

TEST(CameraProperties, WideFisheyeSeesBehind) {
  EquidistantParams p;
  p.max_angle = 2.0;  // 229 degree lens
  p.fx = p.fy = 110;
  EquidistantCamera cam(p);
  const auto rep = check_camera_invariants(cam, 5);
  EXPECT_GT(rep.max_angle_from_z, std::numbers::pi / 2 + 0.3);
  EXPECT_FALSE(cam.project(Eigen::Vector3d(0.1, 0.0, -1.0)).valid);  // outside 2 rad
}

TEST(CameraProperties, RimAndOutsideMask) {
  // Just inside either circle of the annulus is valid, just outside is not,
  // for unprojection and projection alike.
  for (const char* name : {"cata480", "poly640", "omni480", "fisheye480"}) {
    const MountedCamera cam = make_camera(name);
    const auto& ann = cam.model->annulus();
    ASSERT_TRUE(ann.has_value()) << name;
    for (double angle = 0.1; angle < 6.2; angle += 0.7) {
      const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
      const Eigen::Vector2d outer_in = ann->centre + (ann->outer_radius - 1e-6) * dir;
      const Eigen::Vector2d outer_out = ann->centre + (ann->outer_radius + 1e-6) * dir;
      const Bearing in = cam.model->unproject(outer_in);
      EXPECT_TRUE(in.valid) << name << " rim " << angle;
      EXPECT_FALSE(cam.model->unproject(outer_out).valid) << name;
      // A ray slightly beyond the rim projects outside the mask: invalid.
      const Bearing just_in = cam.model->unproject(ann->centre + (ann->outer_radius - 0.5) * dir);
      ASSERT_TRUE(just_in.valid);
      const Eigen::Vector3d beyond = in.bearing + 3.0 * (in.bearing - just_in.bearing);
      JacobianPixelPoint J;
      const Projection p = cam.model->project(beyond, &J);
      EXPECT_FALSE(p.valid) << name;
      EXPECT_TRUE(p.pixel.allFinite());
      EXPECT_EQ(J.norm(), 0.0);
      if (ann->inner_radius > 0) {
        EXPECT_TRUE(cam.model->unproject(ann->centre + (ann->inner_radius + 1e-6) * dir).valid);
        EXPECT_FALSE(cam.model->unproject(ann->centre + (ann->inner_radius - 1e-6) * dir).valid);
      }
    }
    // The image centre (the camera's own reflection) is invalid for the mirrors.
    if (ann->inner_radius > 0) {
      EXPECT_FALSE(cam.model->unproject(ann->centre).valid) << name;
    }
  }
}

TEST(CameraProperties, BadParametersAreRejected) {
  UnifiedParams u;
  u.fx = -1;
  EXPECT_THROW(UnifiedCamera{u}, Error);
  PolynomialParams p;
  p.pol = {70.0, 0.0, 1e-3};  // a0 must be negative
  EXPECT_THROW(PolynomialCamera{p}, Error);
  EquidistantParams e;
  e.max_angle = 4.0;
  EXPECT_THROW(EquidistantCamera{e}, Error);
  EXPECT_THROW(make_camera("nonsense"), Error);
  auto cam = make_camera("cata480");
  EXPECT_THROW(cam.model->set_annulus(Annulus{{0, 0}, 10.0, 5.0}), Error);
}

TEST(CameraProperties, ValidationNamesTheModelFieldAndValue) {
  UnifiedParams u;
  u.fx = -1;
  EXPECT_EQ(u.validate(), "unified.fx = -1: must be > 0");
  try {
    (void)UnifiedCamera(u);
    ADD_FAILURE() << "accepted fx = -1";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "unified.fx = -1: must be > 0");
  }
  PolynomialParams p;
  p.pol = {70.0, 0.0, 1e-3};
  EXPECT_EQ(p.validate(), "polynomial.pol[0] = 70: must be < 0 (a0: the centre sees -z)");
  p.pol = {-70.0};
  EXPECT_EQ(p.validate(), "polynomial.pol.size() = 1: must be >= 2 (a0 and a1)");
  HyperbolicParams h;
  h.outer_radius = std::nan("");
  EXPECT_EQ(h.validate(), "hyperbolic.outer_radius = nan: must be > inner_radius (40)");
  PinholeParams pin;
  pin.height = 0;
  EXPECT_EQ(pin.validate("calib"), "calib.height = 0: must be > 0");
  EXPECT_EQ((Annulus{{0, 0}, 10.0, 5.0}).validate(),
            "annulus.outer_radius = 5: must be > inner_radius (10)");
}

}  // namespace
}  // namespace aploop::camera
