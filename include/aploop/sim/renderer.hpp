#pragma once
// Ray-casting renderer: every pixel's bearing comes from the camera model
// (any aploop::camera model), is rotated into the world with the camera pose
// T_world_cam = T_world_body * T_body_cam, and cast into the scene.
// Anti-aliasing by n x n stratified supersampling, texture filtering by
// mip-maps (footprint from the pixel's angular size), optional motion blur
// (the samples spread over the exposure time), exposure changes, Gaussian
// and salt-and-pepper noise, and exact per-pixel depth (range from the
// camera's viewpoint along the pixel-centre ray). Rows are rendered in
// parallel; the noise is drawn afterwards from a generator seeded per frame,
// so images do not depend on the thread count.

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/camera/catalog.hpp"
#include "aploop/sim/flight_trajectory.hpp"
#include "aploop/sim/scene.hpp"

namespace aploop::sim {

struct RenderOptions {
  int supersampling = 2;  ///< n: n x n samples per pixel (1 = off).
  /// Adaptive anti-aliasing: supersample only pixels whose centre sample
  /// differs from a neighbour's by more than this (radiance in [0, 1]; 0 =
  /// supersample every pixel). Ignored with motion blur.
  double adaptive_threshold = 0.03;
  int threads = 0;                  ///< 0: std::thread::hardware_concurrency().
  double exposure_time = 0.0;       ///< Motion blur: shutter time [s] (0 = off).
  double exposure_amplitude = 0.0;  ///< Brightness gain varies as 1 + A sin(2 pi t / period).
  double exposure_period = 6.0;     ///< [s]
  double gaussian_sigma = 0.0;      ///< Additive Gaussian noise [grey levels].
  double salt_pepper = 0.0;         ///< Fraction of pixels set to 0 or 255.
  bool depth = false;               ///< Also render the depth image.
  unsigned seed = 1;                ///< Noise seed (combined with the frame index).
  [[nodiscard]] std::string validate(std::string_view owner = "render") const;
};

struct Frame {
  cv::Mat image;  ///< CV_8U, camera resolution, 0 outside the mask
  cv::Mat depth;  ///< CV_32F metres (0: no surface or masked) when requested
};

class Renderer {
 public:
  Renderer(const Scene& scene, const camera::MountedCamera& camera, RenderOptions options);
  /// Renders the view at time t of `trajectory`; `frame_index` seeds the noise.
  [[nodiscard]] Frame render(const FlightTrajectory& trajectory, double t,
                             std::size_t frame_index) const;
  /// Renders from a fixed body pose (no motion blur).
  [[nodiscard]] Frame render(const Eigen::Isometry3d& T_world_body, std::size_t frame_index,
                             double t = 0.0) const;
  [[nodiscard]] const RenderOptions& options() const { return options_; }

 private:
  Frame render_poses(const std::vector<Eigen::Isometry3d>& T_world_cam,
                     const Eigen::Isometry3d& T_world_cam_centre, double t,
                     std::size_t frame_index) const;
  const Scene& scene_;
  const camera::MountedCamera& camera_;
  RenderOptions options_;
  int width_, height_, samples_;
  std::vector<Eigen::Vector3f> bearings_;  ///< per pixel, per sample (camera frame)
  std::vector<Eigen::Vector3f> centres_;   ///< pixel-centre bearings
  std::vector<float> pixel_angle_;         ///< angular size of a sample [rad]
  std::vector<std::uint8_t> valid_;        ///< pixel in the mask
};

}  // namespace aploop::sim
