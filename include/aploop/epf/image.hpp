#pragma once
// cv::Mat front end of the EPF: 2-D images with 1-4 channels and 3-D volumes
// (cv::Mat with dims == 3), depths CV_8U, CV_16U and CV_32F. The output has
// the input's type (integers rounded and saturated).

#include <opencv2/core/mat.hpp>

#include "aploop/epf/filter.hpp"

namespace aploop::epf {

/// Throws aploop::Error on an empty image, an unsupported depth or channel
/// count, or options that do not fit the image.
cv::Mat denoise_image(const cv::Mat& image, const Options& options, Summary* summary = nullptr);

/// Conversions used by the front end (exposed for tests and benchmarks).
Array array_from_mat(const cv::Mat& image);
cv::Mat mat_from_array(const Array& array, int depth);

}  // namespace aploop::epf
