#pragma once
// Writes a rendered flight as an EuRoC MAV dataset folder (Burri et al.
// 2016), so other VO systems read it unchanged:
//   mav0/cam0/data/<ns>.png, mav0/cam0/data.csv, mav0/cam0/sensor.yaml
//     (+ the native calibration: calib_results.txt, omnidir.yaml or camera.yaml)
//   mav0/depth0/data/<ns>.tiff (32-bit float range in metres, optional)
//   mav0/imu0/data.csv, mav0/imu0/sensor.yaml
//   mav0/state_groundtruth_estimate0/data.csv (200 Hz: p, q, v, true biases)
//   groundtruth.tum (body pose at the camera stamps, seconds)
//   sim.json (scene, camera, seed, options, figures)
// The body frame is the IMU frame (EuRoC's "S"), x forward, y left, z up;
// the world is z up. Everything is written to a temporary sibling folder
// and renamed into place at the end, so a failure leaves no partial dataset.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "aploop/camera/catalog.hpp"
#include "aploop/sim/imu.hpp"
#include "aploop/sim/renderer.hpp"
#include "aploop/sim/scene_catalog.hpp"

namespace aploop::sim {

struct DatasetOptions {
  double camera_rate_hz = 30.0;
  double imu_rate_hz = 200.0;
  std::optional<double> duration;  ///< Overrides the preset's flight time [s].
  RenderOptions render;
  ImuNoise imu;
  unsigned seed = 1;  ///< IMU and image noise (the scene's wobble is set in make_scene).
  std::int64_t start_ns = 1'700'000'000'000'000'000;  ///< Stamp of t = 0.
  bool overwrite = false;                             ///< Replace an existing output folder.
  bool images = true;  ///< false: ground truth and IMU only (no rendering).
  bool quiet = false;  ///< No progress output.
  [[nodiscard]] std::string validate(std::string_view owner = "dataset") const;
};

struct DatasetSummary {
  std::size_t frames = 0, imu_samples = 0;
  double duration_s = 0, path_length_m = 0;
  double render_seconds = 0, frames_per_second = 0;
};

/// Camera stamp of frame k [ns]: start_ns + round(k * 1e9 / rate).
std::int64_t frame_stamp_ns(const DatasetOptions& options, std::size_t k);

DatasetSummary write_euroc_dataset(const SceneSpec& scene, const camera::MountedCamera& camera,
                                   const DatasetOptions& options, const std::filesystem::path& out);

}  // namespace aploop::sim
