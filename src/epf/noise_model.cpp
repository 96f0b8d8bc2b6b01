#include "aploop/epf/noise_model.hpp"

#include <cmath>
#include <opencv2/core.hpp>
#include <random>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::epf {

std::string NoiseModel::validate(std::string_view owner) const {
  Validator v(owner);
  v.non_negative("sigma", sigma).in_range("impulses", impulses, 0.0, 1.0);
  v.finite("low", low).finite("high", high);
  v.check(high >= low, "high", high, ">= low (" + format_value(low) + ")");
  return v.message();
}

cv::Mat add_noise(const cv::Mat& image, const NoiseModel& model) {
  require_valid(model.validate());
  if (image.empty()) throw Error("image: empty");
  cv::Mat f;
  image.convertTo(f, CV_MAKETYPE(CV_64F, image.channels()));
  f = f.reshape(1, static_cast<int>(image.total()));  // one row per sample
  std::mt19937 rng(model.seed);
  std::normal_distribution<double> gauss(0.0, model.sigma);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int r = 0; r < f.rows; ++r) {
    auto* px = f.ptr<double>(r);
    for (int c = 0; c < f.cols; ++c) px[c] += gauss(rng);
  }
  for (int r = 0; r < f.rows; ++r) {
    if (uniform(rng) >= model.impulses) continue;
    const int c = static_cast<int>(rng() % static_cast<unsigned>(f.cols));
    f.ptr<double>(r)[c] = uniform(rng) < 0.5 ? model.low : model.high;
  }
  cv::Mat out;
  f.reshape(image.channels(), image.dims == 2 ? image.rows : 1).convertTo(out, image.type());
  if (image.dims != 2) out = out.reshape(image.channels(), image.dims, image.size.p);
  return out;
}

double rmse(const cv::Mat& original, const cv::Mat& test) {
  if (original.size != test.size || original.channels() != test.channels()) {
    throw Error("rmse: images differ in size or channels");
  }
  cv::Mat a, b;
  original.convertTo(a, CV_64F);
  test.convertTo(b, CV_64F);
  const double n = static_cast<double>(original.total()) * original.channels();
  return std::sqrt(std::pow(cv::norm(a, b, cv::NORM_L2), 2) / n);
}

double psnr(const cv::Mat& original, const cv::Mat& test) {
  double max_value = 0;
  cv::minMaxLoc(original.reshape(1, 1), nullptr, &max_value);
  return 20.0 * std::log10(max_value / rmse(original, test));
}

}  // namespace aploop::epf
