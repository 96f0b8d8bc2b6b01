#pragma once
// Grey-level textures for the synthetic world, with a mip-map pyramid so far
// surfaces are filtered instead of aliasing (trilinear lookup, Williams 1983).
// Photographic textures come from the Debian package opencv-doc
// (/usr/share/doc/opencv-doc/examples/data); procedural ones (fBm value
// noise, bricks, tiles, windows) add detail at every scale for corner
// detectors.

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace aploop::sim {

class Texture {
 public:
  /// `image`: any 8-bit or float image; stored as float grey in [0, 1].
  explicit Texture(const cv::Mat& image, std::string name = {});
  /// Value at texture coordinates (u, v) in texels of level 0, mirrored
  /// repeat addressing, filtered for a footprint of `footprint` texels.
  [[nodiscard]] float sample(double u, double v, double footprint) const;
  [[nodiscard]] int size() const { return levels_.front().cols; }
  [[nodiscard]] const std::string& name() const { return name_; }

 private:
  [[nodiscard]] float bilinear(const cv::Mat& level, double u, double v) const;
  std::vector<cv::Mat> levels_;
  std::string name_;
};

/// Procedural generators (deterministic for a seed), 8-bit, size x size.
cv::Mat value_noise(int size, unsigned seed, int octaves = 6, int base_cells = 4);
cv::Mat brick_pattern(int size, unsigned seed);
cv::Mat tile_pattern(int size, unsigned seed);
cv::Mat window_facade(int size, unsigned seed);

/// Default folder of the opencv-doc sample images.
std::filesystem::path default_photo_dir();

/// Loads a photo as a square-ish texture mixed with fine procedural noise
/// (so even smooth photo regions carry corners); falls back to procedural
/// noise, with `fallback` set, when the file is missing.
std::shared_ptr<Texture> photo_texture(const std::string& file, unsigned seed,
                                       bool* fallback = nullptr);

}  // namespace aploop::sim
