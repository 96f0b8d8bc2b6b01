#pragma once
// Calibration files in the formats users already have (design.md):
// - OCamCalib calib_results.txt for the polynomial model (Scaramuzza 2006);
//   note that its centre line stores the row first, then the column.
// - OpenCV omnidir YAML (cv::FileStorage: camera_matrix, distortion_coefficients
//   k1 k2 p1 p2, xi) for the unified model (Mei 2007).
// - aploop camera YAML (cv::FileStorage, key "model") for the hyperbolic,
//   pinhole, equidistant and equirectangular models.
// Readers throw aploop::Error naming the file, line or key on bad input.

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "aploop/camera/camera_model.hpp"
#include "aploop/camera/polynomial.hpp"
#include "aploop/camera/unified.hpp"

namespace aploop::camera {

/// Parsed OCamCalib file: the model plus the optional aploop mask extension
/// (a "#aploop mask ..." comment followed by "centre_row centre_col inner
/// outer"; OCamCalib's own reader stops before it).
struct OcamCalibration {
  PolynomialParams params;
  std::optional<Annulus> annulus;
};

OcamCalibration parse_ocamcalib(std::string_view text, const std::string& source);
OcamCalibration read_ocamcalib(const std::filesystem::path& path);
std::string format_ocamcalib(const PolynomialParams& params,
                             const std::optional<Annulus>& annulus = std::nullopt);

/// Reads an OpenCV omnidir YAML. The image size comes from image_width /
/// image_height (written by aploop; OpenCV's sample omits them) or, when
/// absent, from `fallback_size` (throws if neither is there).
struct OmnidirCalibration {
  UnifiedParams params;
  std::optional<Annulus> annulus;
};
OmnidirCalibration read_omnidir_yaml(const std::filesystem::path& path,
                                     std::optional<cv::Size> fallback_size = std::nullopt);
void write_omnidir_yaml(const std::filesystem::path& path, const UnifiedParams& params,
                        const std::optional<Annulus>& annulus = std::nullopt);

/// Loads any supported calibration: *.txt = OCamCalib, *.yaml/*.yml = omnidir
/// YAML when it has "xi", else aploop camera YAML ("model" key).
std::unique_ptr<CameraModel> load_camera(const std::filesystem::path& path);

/// Writes `camera` in its native format (OCamCalib text for polynomial,
/// omnidir YAML for unified, aploop YAML otherwise); returns the file name
/// used inside `dir` ("calib_results.txt", "omnidir.yaml" or "camera.yaml").
std::string save_camera(const CameraModel& camera, const std::filesystem::path& dir);

}  // namespace aploop::camera
