// Fitting the hyperbolic model: exact recovery of a hyperbolic camera, and
// the size of the mismatch for the UZH-like polynomial camera.
#include "aploop/camera/model_fit.hpp"

#include <gtest/gtest.h>

#include "aploop/camera/catalog.hpp"
#include "aploop/core/error.hpp"

namespace aploop::camera {
namespace {

TEST(ModelFit, RecoversAHyperbolicCameraExactly) {
  HyperbolicParams truth;
  truth.a = 0.025;
  truth.b = 0.018;
  truth.scale = 0.04 / 230;
  const HyperbolicCamera cam(truth);
  const HyperbolicFit fit = fit_hyperbolic(cam, truth.b);
  EXPECT_LT(fit.rms_px, 1e-6);
  EXPECT_NEAR(fit.params.a, truth.a, 1e-8);
  EXPECT_NEAR(fit.params.scale, truth.scale, 1e-11);
  EXPECT_GT(fit.samples, 500);
}

TEST(ModelFit, PolynomialCameraIsApproximatedToAFewPixels) {
  const MountedCamera poly = make_camera("poly640");
  const HyperbolicFit fit = fit_hyperbolic(*poly.model);
  // The UZH-like polynomial maps the horizon to 143 px and 43 degrees up to
  // 235 px, which needs xi ~ 1.23 in the unified model; a hyperbolic mirror
  // has xi = a / eps < 1, so the best hyperbolic fit stays pixels off: the
  // thesis's model mismatch, quantified.
  EXPECT_GT(fit.rms_px, 5.0);
  EXPECT_LT(fit.rms_px, 40.0);
  const double eps = std::hypot(fit.params.a, fit.params.b);
  EXPECT_GT(fit.params.a / eps, 0.7);
  ::testing::Test::RecordProperty("poly640_xi", std::to_string(fit.params.a / eps));
  ::testing::Test::RecordProperty("poly640_rms_px", std::to_string(fit.rms_px));
  ::testing::Test::RecordProperty("poly640_max_px", std::to_string(fit.max_px));
  EXPECT_EQ(fit.params.width, 640);
  EXPECT_DOUBLE_EQ(fit.params.cx, 319.5);
  const HyperbolicCamera fitted(fit.params);  // a valid camera
  EXPECT_TRUE(fitted.unproject({319.5 + 150, 239.5}).valid);
}

TEST(ModelFit, NeedsAMask) {
  EXPECT_THROW(fit_hyperbolic(*make_camera("pinhole640").model), Error);
}

}  // namespace
}  // namespace aploop::camera
