#include "aploop/sim/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "aploop/core/error.hpp"
#include "aploop/core/log.hpp"
#include "aploop/core/parallel.hpp"
#include "aploop/core/stopwatch.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::sim {

std::string RenderOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.in_range("supersampling", supersampling, 1, 8);
  v.check(threads >= 0, "threads", threads, ">= 0 (0 = all cores)");
  v.in_range("exposure_time", exposure_time, 0.0, 0.1);
  v.check(exposure_amplitude >= 0.0 && exposure_amplitude < 1.0, "exposure_amplitude",
          exposure_amplitude, "in [0, 1)");
  v.positive("exposure_period", exposure_period);
  v.in_range("gaussian_sigma", gaussian_sigma, 0.0, 255.0);
  v.in_range("salt_pepper", salt_pepper, 0.0, 1.0);
  v.in_range("adaptive_threshold", adaptive_threshold, 0.0, 1.0);
  return v.message();
}

Renderer::Renderer(const Scene& scene, const camera::MountedCamera& camera, RenderOptions options)
    : scene_(scene), camera_(camera), options_(options) {
  require_valid(options_.validate());
  require(camera.model != nullptr, "render: camera has no model");
  const Stopwatch stopwatch;
  width_ = camera.model->width();
  height_ = camera.model->height();
  const int n = options_.supersampling;
  samples_ = n * n;
  const std::size_t pixels = static_cast<std::size_t>(width_) * height_;
  bearings_.assign(pixels * samples_, Eigen::Vector3f::Zero());
  centres_.assign(pixels, Eigen::Vector3f::Zero());
  pixel_angle_.assign(pixels, 0.0f);
  valid_.assign(pixels, 0);
  // The camera model is fixed: unproject every sample once (a LUT).
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      const std::size_t p = static_cast<std::size_t>(v) * width_ + u;
      const auto c = camera.model->unproject({u, v});
      if (!c.valid) continue;
      valid_[p] = 1;
      centres_[p] = c.bearing.cast<float>();
      // Angular size from the neighbouring pixel's bearing.
      const auto nb = camera.model->unproject({u + 0.5, v});
      const auto nb2 = camera.model->unproject({u, v + 0.5});
      double angle = 0.0;
      if (nb.valid)
        angle = std::max(angle, 2.0 * std::acos(std::clamp(nb.bearing.dot(c.bearing), -1.0, 1.0)));
      if (nb2.valid)
        angle = std::max(angle, 2.0 * std::acos(std::clamp(nb2.bearing.dot(c.bearing), -1.0, 1.0)));
      pixel_angle_[p] = static_cast<float>(angle / n);
      for (int sy = 0; sy < n; ++sy) {
        for (int sx = 0; sx < n; ++sx) {
          const Eigen::Vector2d q(u - 0.5 + (sx + 0.5) / n, v - 0.5 + (sy + 0.5) / n);
          const auto b = camera.model->unproject(q);
          // Samples beyond the rim take the centre ray (edge pixels stay defined).
          bearings_[p * samples_ + sy * n + sx] = (b.valid ? b.bearing : c.bearing).cast<float>();
        }
      }
    }
  }
  APLOOP_LOG(debug, "render: look-up table of " + camera.name + " (" + camera.model->type() +
                        "), " + std::to_string(width_) + "x" + std::to_string(height_) +
                        " pixels, " + std::to_string(std::count(valid_.begin(), valid_.end(), 1)) +
                        " inside the mask, " + std::to_string(samples_) + " rays per pixel, " +
                        std::to_string(std::lround(stopwatch.elapsed_ms())) + " ms");
}

Frame Renderer::render(const FlightTrajectory& trajectory, double t,
                       std::size_t frame_index) const {
  std::vector<Eigen::Isometry3d> poses;
  for (int s = 0; s < samples_; ++s) {
    // Motion blur: sample s at its own time inside the shutter interval.
    const double ts = options_.exposure_time > 0.0
                          ? t + options_.exposure_time * ((s + 0.5) / samples_ - 0.5)
                          : t;
    poses.push_back(trajectory.state(std::clamp(ts, 0.0, trajectory.duration())).T_world_body *
                    camera_.T_body_cam);
  }
  const Eigen::Isometry3d centre = trajectory.state(t).T_world_body * camera_.T_body_cam;
  return render_poses(poses, centre, t, frame_index);
}

Frame Renderer::render(const Eigen::Isometry3d& T_world_body, std::size_t frame_index,
                       double t) const {
  const Eigen::Isometry3d T = T_world_body * camera_.T_body_cam;
  return render_poses(std::vector<Eigen::Isometry3d>(samples_, T), T, t, frame_index);
}

Frame Renderer::render_poses(const std::vector<Eigen::Isometry3d>& T_world_cam,
                             const Eigen::Isometry3d& T_world_cam_centre, double t,
                             std::size_t frame_index) const {
  Frame frame;
  cv::Mat radiance(height_, width_, CV_32F, cv::Scalar(0));
  if (options_.depth) frame.depth = cv::Mat(height_, width_, CV_32F, cv::Scalar(0));
  std::vector<Eigen::Matrix3f> R;
  std::vector<Eigen::Vector3d> origin;
  for (const auto& T : T_world_cam) {
    R.push_back(T.linear().cast<float>());
    origin.push_back(T.translation());
  }
  const Eigen::Matrix3f Rc = T_world_cam_centre.linear().cast<float>();
  const Eigen::Vector3d oc = T_world_cam_centre.translation();
  const int threads = options_.threads;
  // Adaptive anti-aliasing (no motion blur): shade the pixel-centre ray with
  // the whole pixel's texture footprint first, then supersample only pixels
  // whose value differs from a neighbour's by more than the threshold (edges
  // and fine detail; mip-mapping already filters smooth texture areas).
  const bool adaptive =
      options_.adaptive_threshold > 0.0 && samples_ > 1 && options_.exposure_time == 0.0;
  cv::Mat centre;
  if (adaptive) centre = cv::Mat(height_, width_, CV_32F, cv::Scalar(0));
  // Rows are handed out dynamically: rows through the mirror cost more than
  // the masked corners.
  auto run = [&](const std::function<void(int)>& row) {
    parallel_for(static_cast<std::size_t>(height_), threads,
                 [&](std::size_t v) { row(static_cast<int>(v)); });
  };
  auto supersample = [&](std::size_t p) {
    float sum = 0.0f;
    for (int s = 0; s < samples_; ++s) {
      const Eigen::Vector3d d = (R[s] * bearings_[p * samples_ + s]).cast<double>().normalized();
      sum += scene_.shade(origin[s], d, pixel_angle_[p]);
    }
    return sum / samples_;
  };
  if (adaptive) {
    run([&](int v) {
      {
        float* c = centre.ptr<float>(v);
        float* dep = options_.depth ? frame.depth.ptr<float>(v) : nullptr;
        for (int u = 0; u < width_; ++u) {
          const std::size_t p = static_cast<std::size_t>(v) * width_ + u;
          if (!valid_[p]) continue;
          const Eigen::Vector3d d = (Rc * centres_[p]).cast<double>().normalized();
          double depth = 0.0;
          c[u] = scene_.shade(oc, d, pixel_angle_[p] * options_.supersampling, &depth);
          if (dep) dep[u] = static_cast<float>(depth);
        }
      }
    });
  }
  const float threshold = static_cast<float>(options_.adaptive_threshold);
  run([&](int v) {
    {
      float* out = radiance.ptr<float>(v);
      float* dep = options_.depth && !adaptive ? frame.depth.ptr<float>(v) : nullptr;
      for (int u = 0; u < width_; ++u) {
        const std::size_t p = static_cast<std::size_t>(v) * width_ + u;
        if (!valid_[p]) continue;
        if (adaptive) {
          const float c = centre.at<float>(v, u);
          float contrast = 0.0f;
          for (int dv = -1; dv <= 1; ++dv) {
            for (int du = -1; du <= 1; ++du) {
              const int uu = u + du, vv = v + dv;
              if (uu < 0 || vv < 0 || uu >= width_ || vv >= height_) continue;
              if (!valid_[static_cast<std::size_t>(vv) * width_ + uu]) continue;
              contrast = std::max(contrast, std::abs(centre.at<float>(vv, uu) - c));
            }
          }
          out[u] = contrast > threshold ? supersample(p) : c;
          continue;
        }
        out[u] = supersample(p);
        if (dep) {
          const Eigen::Vector3d d = (Rc * centres_[p]).cast<double>().normalized();
          const auto hit = scene_.intersect(oc, d);
          dep[u] = hit ? static_cast<float>(hit->t) : 0.0f;
        }
      }
    }
  });
  // Exposure, noise and quantisation (single-threaded: deterministic).
  const double gain = 1.0 + options_.exposure_amplitude *
                                std::sin(2.0 * std::numbers::pi * t / options_.exposure_period);
  std::mt19937_64 rng(options_.seed * 0x9E3779B97F4A7C15ull + frame_index * 0xBF58476D1CE4E5B9ull +
                      7);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  frame.image = cv::Mat(height_, width_, CV_8U, cv::Scalar(0));
  for (int v = 0; v < height_; ++v) {
    const float* in = radiance.ptr<float>(v);
    std::uint8_t* out = frame.image.ptr<std::uint8_t>(v);
    for (int u = 0; u < width_; ++u) {
      if (!valid_[static_cast<std::size_t>(v) * width_ + u]) continue;
      double value = 255.0 * gain * in[u];
      if (options_.gaussian_sigma > 0) value += options_.gaussian_sigma * gauss(rng);
      if (options_.salt_pepper > 0 && uni(rng) < options_.salt_pepper)
        value = uni(rng) < 0.5 ? 0 : 255;
      out[u] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0l, 255l));
    }
  }
  return frame;
}

}  // namespace aploop::sim
