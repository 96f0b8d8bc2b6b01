#pragma once
// The thesis's noise model (../shared/spec/epf.md), for demos, tests and
// benchmarks: Gaussian white noise on every channel, then salt-and-pepper on
// one random channel of a fraction of the samples. Deterministic per seed.

#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <string_view>

namespace aploop::epf {

struct NoiseModel {
  double sigma = 5.0;      ///< Gaussian sigma per channel, sample units.
  double impulses = 0.04;  ///< Fraction of samples with one channel set to min or max.
  double low = 0.0;        ///< "pepper" value.
  double high = 255.0;     ///< "salt" value (the depth's maximum for integer images).
  std::uint32_t seed = 1;
  /// "" when valid, else "<owner>.<field> = <value>: must be <constraint>".
  [[nodiscard]] std::string validate(std::string_view owner = "noise") const;
};

/// Corrupted copy of `image` (any depth OpenCV holds, 1-4 channels); integer
/// results are rounded and saturated.
cv::Mat add_noise(const cv::Mat& image, const NoiseModel& model);

/// RMSE over all samples and channels, and PSNR = 20 log10(max(original) / RMSE)
/// as the thesis defines it. Throws aploop::Error on mismatched sizes.
double rmse(const cv::Mat& original, const cv::Mat& test);
double psnr(const cv::Mat& original, const cv::Mat& test);

}  // namespace aploop::epf
