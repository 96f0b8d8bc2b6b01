#include "aploop/sim/rgbd_camera.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "aploop/core/error.hpp"
#include "aploop/core/parallel.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/sim/ray_cast.hpp"

namespace aploop::sim {
namespace {

// splitmix64: independent seeds for every row from (seed, row).
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

std::string RgbdIntrinsics::validate(std::string_view owner) const {
  Validator v(owner);
  v.in_range("width", width, 1, 8192);
  v.in_range("height", height, 1, 8192);
  v.positive("fx", fx).positive("fy", fy).finite("cx", cx).finite("cy", cy);
  return v.message();
}

std::string RgbdRenderOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.nested(intrinsics.validate(v.child("intrinsics")));
  v.nested(noise.validate(v.child("noise")));
  v.at_least("threads", threads, 0);
  return v.message();
}

Eigen::Vector3d label_colour(int label, const std::string& name) {
  if (label == 1) return {176, 148, 112};  // table: light wood
  if (name.find("red") != std::string::npos) return {200, 30, 30};
  if (name.find("green") != std::string::npos) return {60, 170, 50};
  if (name.find("yellow") != std::string::npos) return {230, 200, 40};
  if (name.find("blue") != std::string::npos) return {40, 80, 200};
  static const Eigen::Vector3d kPalette[] = {{70, 110, 200}, {230, 140, 40},  {150, 80, 170},
                                             {40, 160, 160}, {200, 200, 200}, {120, 90, 60},
                                             {220, 90, 140}, {100, 100, 100}};
  return kPalette[static_cast<std::size_t>(label) % 8];
}

RgbdFrame render_rgbd(const TabletopWorld& world, const Eigen::Isometry3d& T_world_camera,
                      const RgbdRenderOptions& o, std::uint64_t seed) {
  require_valid(o.validate());
  const RayCaster caster(world);
  const auto bodies = world.bodies();
  std::vector<Eigen::Vector3d> colours;
  for (std::size_t b = 0; b < bodies.size(); ++b)
    colours.push_back(label_colour(static_cast<int>(b) + 1, bodies[b].name));
  const auto& K = o.intrinsics;
  const auto& n = o.noise;
  const int w = K.width, h = K.height;
  RgbdFrame f;
  f.rgb = cv::Mat(h, w, CV_8UC3, cv::Scalar(0, 0, 0));
  f.depth = cv::Mat(h, w, CV_32F, cv::Scalar(0));
  f.labels = cv::Mat(h, w, CV_16U, cv::Scalar(0));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  f.cloud.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h),
                 LabelledPoint{nan, nan, nan, 0, 0, 0, 0});
  const Eigen::Vector3d origin = T_world_camera.translation();
  const Eigen::Matrix3d R = T_world_camera.linear();
  // Light from above and behind the camera, so tops and fronts are lit.
  const Eigen::Vector3d light = (Eigen::Vector3d(0, 0, 1) - 0.5 * R.col(2)).normalized();
  const double max_incidence = n.max_incidence_deg * std::numbers::pi / 180.0;
  const double f_mean = 0.5 * (K.fx + K.fy);
  std::vector<int> valid(static_cast<std::size_t>(h), 0);
  parallel_for(static_cast<std::size_t>(h), o.threads, [&](std::size_t row) {
    std::mt19937_64 rng(mix(seed ^ mix(row)));
    std::normal_distribution<double> gauss(0.0, 1.0);
    const int v = static_cast<int>(row);
    const auto cast_pixel = [&](double u, double vv) {
      const Eigen::Vector3d ray_c((u - K.cx) / K.fx, (vv - K.cy) / K.fy, 1.0);
      const Eigen::Vector3d dir = (R * ray_c).normalized();
      auto hit = caster.cast(origin, dir);
      return std::pair{hit, dir};
    };
    for (int u = 0; u < w; ++u) {
      auto [hit, dir] = cast_pixel(u, v);
      if (!hit) continue;
      // Colour from the pixel's own ray (the colour camera has no depth noise).
      const Eigen::Vector3d c = colours[static_cast<std::size_t>(hit->body)] *
                                (0.35 + 0.65 * std::max(0.0, hit->normal.dot(light)));
      const cv::Vec3b bgr(static_cast<std::uint8_t>(std::min(255.0, c.z())),
                          static_cast<std::uint8_t>(std::min(255.0, c.y())),
                          static_cast<std::uint8_t>(std::min(255.0, c.x())));
      f.rgb.at<cv::Vec3b>(v, u) = bgr;
      double theta = std::acos(std::min(1.0, std::abs(hit->normal.dot(dir))));
      if (n.factor > 0) {
        // Lateral noise: the depth at this pixel comes from a surface point
        // seen a little off the pixel centre (Nguyen et al. 2012, eq. 3).
        const double s = n.factor * lateral_sigma_px(theta);
        // Named draws, v's first: the order of a call's arguments is
        // unspecified and this is x86-64 GCC's (docs/development.md,
        // "Raspberry Pi"), so one seed gives the same noise on a Pi.
        const double dv = s * gauss(rng), du = s * gauss(rng);
        std::tie(hit, dir) = cast_pixel(u + du, v + dv);
        if (!hit) continue;
        theta = std::acos(std::min(1.0, std::abs(hit->normal.dot(dir))));
        if (theta > max_incidence) continue;
      }
      const Eigen::Vector3d p_world = origin + hit->t * dir;
      double z = (R.transpose() * (p_world - origin)).z();
      if (n.factor > 0) {
        z += n.factor * axial_sigma(z, theta) * gauss(rng);
        z = quantise_depth(z, f_mean, n.baseline, n.disparity_subpixel);
      }
      if (!(z >= n.min_range && z <= n.max_range)) continue;
      // The measured point: the pixel centre's ray at the measured depth.
      const Eigen::Vector3d p_cam(z * (u - K.cx) / K.fx, z * (v - K.cy) / K.fy, z);
      const Eigen::Vector3d p = T_world_camera * p_cam;
      const int label = hit->body + 1;
      auto& q = f.cloud[static_cast<std::size_t>(v) * static_cast<std::size_t>(w) +
                        static_cast<std::size_t>(u)];
      q = {static_cast<float>(p.x()),
           static_cast<float>(p.y()),
           static_cast<float>(p.z()),
           bgr[2],
           bgr[1],
           bgr[0],
           static_cast<std::uint32_t>(label)};
      f.depth.at<float>(v, u) = static_cast<float>(z);
      f.labels.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(label);
      ++valid[row];
    }
  });
  for (const int c : valid) f.valid_points += c;
  return f;
}

}  // namespace aploop::sim
