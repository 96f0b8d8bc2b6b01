#include "aploop/epf/image.hpp"

#include <opencv2/core.hpp>

#include "aploop/core/error.hpp"
#include "aploop/core/parallel.hpp"
#include "grid.hpp"
#include "planar.hpp"

namespace aploop::epf {
namespace {

std::string depth_name(int depth) {
  switch (depth) {
    case CV_8U:
      return "8-bit unsigned";
    case CV_8S:
      return "8-bit signed";
    case CV_16U:
      return "16-bit unsigned";
    case CV_16S:
      return "16-bit signed";
    case CV_32S:
      return "32-bit integer";
    case CV_32F:
      return "32-bit float";
    case CV_64F:
      return "64-bit float";
    default:
      return "depth " + std::to_string(depth);
  }
}

}  // namespace

namespace {
/// Throws on images the EPF does not take; returns the channel count.
int array_shape_check(const cv::Mat& image) {
  if (image.empty()) throw Error("image: empty");
  if (image.dims != 2 && image.dims != 3) {
    throw Error("image: " + std::to_string(image.dims) +
                " dimensions (2-D images and 3-D volumes supported)");
  }
  const int depth = image.depth();
  if (depth != CV_8U && depth != CV_16U && depth != CV_32F) {
    throw Error("image: unsupported depth " + depth_name(depth) +
                " (8-bit, 16-bit unsigned and float supported)");
  }
  if (image.dims == 2 && image.channels() > 4) {
    throw Error("image: " + std::to_string(image.channels()) + " channels (1-4 supported)");
  }
  return image.channels();
}
}  // namespace

Array array_from_mat(const cv::Mat& image) {
  (void)array_shape_check(image);
  std::vector<std::size_t> shape;
  for (int d = 0; d < image.dims; ++d) shape.push_back(static_cast<std::size_t>(image.size[d]));
  Array a(shape, image.channels());
  cv::Mat f;
  image.convertTo(f, CV_MAKETYPE(CV_32F, image.channels()));
  if (!f.isContinuous()) f = f.clone();
  std::copy(f.ptr<float>(), f.ptr<float>() + a.data.size(), a.data.begin());
  return a;
}

cv::Mat mat_from_array(const Array& array, int depth) {
  std::vector<int> sizes;
  for (auto s : array.shape) sizes.push_back(static_cast<int>(s));
  if (sizes.size() == 1) sizes.insert(sizes.begin(), 1);  // a signal becomes a 1-row image
  cv::Mat f(static_cast<int>(sizes.size()), sizes.data(), CV_MAKETYPE(CV_32F, array.channels),
            const_cast<float*>(array.data.data()));
  cv::Mat out;
  f.convertTo(out, CV_MAKETYPE(depth, array.channels));  // rounds and saturates integers
  return out;
}

cv::Mat denoise_image(const cv::Mat& image, const Options& options, Summary* summary) {
  if (image.dims != 2 || image.empty()) {
    return mat_from_array(filter(array_from_mat(image), options, summary), image.depth());
  }
  (void)array_shape_check(image);
  // 2-D images go straight to channel planes and back (no interleaved float
  // copy); integer images cannot hold NaN, float ones are checked.
  const auto rows = static_cast<std::size_t>(image.rows);
  const auto cols = static_cast<std::size_t>(image.cols);
  std::vector<cv::Mat> channels;
  cv::split(image, channels);
  const auto C = channels.size();
  std::vector<detail::Plane> planes;
  for (std::size_t c = 0; c < C; ++c) planes.emplace_back(rows * cols);
  // Conversions run per channel on the filter's threads: at the default 3x3
  // window they are a fixed share of a frame's time.
  std::vector<char> finite(C, 1);
  aploop::parallel_for(C, options.threads, [&](std::size_t c) {
    cv::Mat view(image.rows, image.cols, CV_32F, planes[c].data());
    channels[c].convertTo(view, CV_32F);
    if (image.depth() == CV_32F && !cv::checkRange(view)) finite[c] = 0;
  });
  for (const char f : finite) {
    if (f == 0) throw Error("image: holds NaN or Inf values");
  }
  const auto out = detail::filter_planes(std::move(planes), {rows, cols}, options, summary);
  std::vector<cv::Mat> result(out.size());
  aploop::parallel_for(out.size(), options.threads, [&](std::size_t c) {
    cv::Mat view(image.rows, image.cols, CV_32F, const_cast<float*>(out[c].data()));
    view.convertTo(result[c], image.depth());  // rounds and saturates integers
  });
  cv::Mat merged;
  cv::merge(result, merged);
  return merged;
}

}  // namespace aploop::epf
