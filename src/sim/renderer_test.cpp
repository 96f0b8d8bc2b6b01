// Renderer: exact depth through the camera models, determinism, noise,
// exposure and motion blur.
#include "aploop/sim/renderer.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "aploop/core/error.hpp"
#include "aploop/sim/scene_catalog.hpp"

namespace aploop::sim {
namespace {

// A closed 4 x 4 x 2.5 m room with textured walls: every surface point lies
// on one of six known planes.
Scene box_room() {
  Scene s;
  const int m = s.add_material({std::make_shared<Texture>(value_noise(128, 3)), 1.0, 0.6});
  s.boxes.push_back({{-2.2, -2.2, 0}, {-2, 2.2, 2.5}, m});
  s.boxes.push_back({{2, -2.2, 0}, {2.2, 2.2, 2.5}, m});
  s.boxes.push_back({{-2, -2.2, 0}, {2, -2, 2.5}, m});
  s.boxes.push_back({{-2, 2, 0}, {2, 2.2, 2.5}, m});
  s.ground_material = m;
  s.ceiling_height = 2.5;
  s.ceiling_material = m;
  s.sky = false;
  s.build();
  return s;
}

Eigen::Isometry3d pose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

class DepthTest : public ::testing::TestWithParam<std::string> {};

TEST_P(DepthTest, DepthPutsEveryPixelOnTheRoomsPlanes) {
  const Scene scene = box_room();
  const auto cam = camera::make_camera(GetParam());
  RenderOptions o;
  o.depth = true;
  o.supersampling = 1;
  const Renderer r(scene, cam, o);
  const Eigen::Isometry3d T_wb = pose(0.3, -0.2, 1.1, 0.4);
  const Frame f = r.render(T_wb, 0);
  const Eigen::Isometry3d T_wc = T_wb * cam.T_body_cam;
  int checked = 0;
  for (int v = 0; v < f.depth.rows; v += 4) {
    for (int u = 0; u < f.depth.cols; u += 4) {
      const auto b = cam.model->unproject({u, v});
      const float d = f.depth.at<float>(v, u);
      if (!b.valid) {
        EXPECT_EQ(d, 0.0f);
        EXPECT_EQ(f.image.at<std::uint8_t>(v, u), 0);
        continue;
      }
      ASSERT_GT(d, 0.0f);  // closed room: every ray hits
      const Eigen::Vector3d X = T_wc * (static_cast<double>(d) * b.bearing);
      const double plane =
          std::min({std::abs(std::abs(X.x()) - 2.0), std::abs(std::abs(X.y()) - 2.0),
                    std::abs(X.z()), std::abs(X.z() - 2.5)});
      EXPECT_LT(plane, 2e-5) << u << "," << v << " " << X.transpose();
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

INSTANTIATE_TEST_SUITE_P(AllCatalog, DepthTest, ::testing::ValuesIn(camera::camera_names()));

TEST(Renderer, DeterministicAndIndependentOfThreads) {
  const Scene scene = box_room();
  const auto cam = camera::make_camera("cata480");
  RenderOptions one, two;
  one.threads = 1;
  two.threads = 2;
  one.gaussian_sigma = two.gaussian_sigma = 3.0;
  const Frame a = Renderer(scene, cam, one).render(pose(0, 0, 1, 0), 5);
  const Frame b = Renderer(scene, cam, two).render(pose(0, 0, 1, 0), 5);
  EXPECT_EQ(cv::norm(a.image, b.image, cv::NORM_INF), 0.0);
  const Frame c =
      Renderer(scene, cam, two).render(pose(0, 0, 1, 0), 6);  // other frame: other noise
  EXPECT_GT(cv::norm(a.image, c.image, cv::NORM_INF), 0.0);
}

TEST(Renderer, NoiseAndExposureHaveTheRequestedStatistics) {
  const Scene scene = box_room();
  const auto cam = camera::make_camera("cata480");
  const cv::Mat mask = cam.model->mask();
  RenderOptions clean;
  clean.supersampling = 1;
  const Frame ref = Renderer(scene, cam, clean).render(pose(0, 0, 1, 0), 1);
  RenderOptions noisy = clean;
  noisy.gaussian_sigma = 6.0;
  const Frame g = Renderer(scene, cam, noisy).render(pose(0, 0, 1, 0), 1);
  cv::Mat diff;
  cv::subtract(g.image, ref.image, diff, mask, CV_32F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(diff, mean, stddev, mask);
  EXPECT_NEAR(stddev[0], 6.0, 0.3);
  EXPECT_NEAR(mean[0], 0.0, 0.2);
  RenderOptions sp = clean;
  sp.salt_pepper = 0.04;
  const Frame s = Renderer(scene, cam, sp).render(pose(0, 0, 1, 0), 1);
  int changed = 0, extreme = 0;
  const int valid = cv::countNonZero(mask);
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) {
      if (!mask.at<std::uint8_t>(v, u)) continue;
      const int x = s.image.at<std::uint8_t>(v, u);
      changed += x != ref.image.at<std::uint8_t>(v, u);
      extreme += x == 0 || x == 255;
    }
  EXPECT_NEAR(static_cast<double>(extreme) / valid, 0.04, 0.005);
  EXPECT_LE(changed, extreme);
  // Exposure: gain 1 + A sin(2 pi t / period) at a quarter period = 1 + A.
  RenderOptions bright = clean;
  bright.exposure_amplitude = 0.3;
  const Frame e =
      Renderer(scene, cam, bright).render(pose(0, 0, 1, 0), 1, bright.exposure_period / 4);
  EXPECT_NEAR(cv::mean(e.image, mask)[0] / cv::mean(ref.image, mask)[0], 1.3, 0.02);
}

TEST(Renderer, MotionBlurSmoothsAFastTurn) {
  const Scene scene = box_room();
  const auto cam = camera::make_camera("cata480");
  const FlightTrajectory spin([](double t) { return Waypoint{{0, 0, 1}, 6.0 * t * t}; }, 2.0);
  RenderOptions sharp, blur;
  sharp.supersampling = blur.supersampling = 3;
  blur.exposure_time = 0.02;
  auto energy = [&](const cv::Mat& img) {
    cv::Mat gx;
    cv::Sobel(img, gx, CV_32F, 1, 0);
    return cv::mean(cv::abs(gx), cam.model->mask())[0];
  };
  const double t = 1.5;  // yaw rate 18 rad/s
  const Frame a = Renderer(scene, cam, sharp).render(spin, t, 0);
  const Frame b = Renderer(scene, cam, blur).render(spin, t, 0);
  EXPECT_LT(energy(b.image), 0.8 * energy(a.image));
  EXPECT_THROW(Renderer(scene, cam,
                        [] {
                          RenderOptions o;
                          o.supersampling = 0;
                          return o;
                        }()),
               Error);
}

TEST(Renderer, EveryCameraSeesTheIndoorScene) {
  const auto spec = make_scene("indoor", Preset::kShort, 1);
  const FlightTrajectory traj(spec.design, spec.duration);
  for (const auto& name : camera::camera_names()) {
    const auto cam = camera::make_camera(name);
    RenderOptions o;
    o.supersampling = 1;
    const Frame f = Renderer(spec.scene, cam, o).render(traj, 1.0, 0);
    const cv::Mat mask = cam.model->mask();
    const int valid = cv::countNonZero(mask);
    cv::Mat lit = (f.image > 5) & mask;
    EXPECT_GT(cv::countNonZero(lit), 0.95 * valid) << name;
    cv::Scalar mean, sd;
    cv::meanStdDev(f.image, mean, sd, mask);
    EXPECT_GT(sd[0], 15.0) << name << ": textured, not flat";
  }
}

}  // namespace
}  // namespace aploop::sim

namespace aploop::sim {
namespace {

TEST(Renderer, AdaptiveAntiAliasingMatchesFullSupersampling) {
  const auto spec = make_scene("urban-canyon", Preset::kShort, 1);
  const FlightTrajectory traj(spec.design, spec.duration);
  const auto cam = camera::make_camera("cata480");
  RenderOptions full, adaptive;
  full.adaptive_threshold = 0.0;
  const Frame a = Renderer(spec.scene, cam, full).render(traj, 2.0, 0);
  const Frame b = Renderer(spec.scene, cam, adaptive).render(traj, 2.0, 0);
  const cv::Mat mask = cam.model->mask();
  cv::Mat diff;
  cv::absdiff(a.image, b.image, diff);
  EXPECT_LT(cv::mean(diff, mask)[0], 1.0);  // grey levels
  const int big = cv::countNonZero((diff > 12) & mask);
  EXPECT_LT(big, 0.005 * cv::countNonZero(mask));
  // Without supersampling at all the edges alias: clearly further away.
  RenderOptions none;
  none.supersampling = 1;
  const Frame c = Renderer(spec.scene, cam, none).render(traj, 2.0, 0);
  cv::absdiff(a.image, c.image, diff);
  EXPECT_GT(cv::countNonZero((diff > 12) & mask), 2 * big);
}

}  // namespace
}  // namespace aploop::sim
