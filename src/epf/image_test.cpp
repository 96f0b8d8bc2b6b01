// cv::Mat front end: depths, channel counts, volumes, and refusals.
#include "aploop/epf/image.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "aploop/core/error.hpp"
#include "aploop/epf/noise_model.hpp"

namespace aploop::epf {
namespace {

TEST(Image, KeepsTypeForEveryDepthAndChannelCount) {
  for (int depth : {CV_8U, CV_16U, CV_32F}) {
    for (int channels = 1; channels <= 4; ++channels) {
      cv::Mat m(40, 50, CV_MAKETYPE(depth, channels));
      cv::randu(m, 0, depth == CV_32F ? 1.0 : 200.0);
      const cv::Mat out = denoise_image(m, Options{});
      EXPECT_EQ(out.type(), m.type());
      EXPECT_EQ(out.size(), m.size());
    }
  }
}

TEST(Image, ScaleOfTheDataDoesNotMatterWithAutomaticTau) {
  // The same picture as 8-bit and as 16-bit (x 256) gives the same result up
  // to that scale: tau follows the estimated noise, not a fixed number.
  cv::Mat m8(60, 60, CV_8UC3);
  cv::randn(m8, 120, 6);
  cv::rectangle(m8, {10, 10}, {40, 50}, cv::Scalar(30, 200, 90), cv::FILLED);
  cv::Mat m16;
  m8.convertTo(m16, CV_16UC3, 256);
  cv::Mat a, b;
  denoise_image(m8, Options{}).convertTo(a, CV_32FC3);
  denoise_image(m16, Options{}).convertTo(b, CV_32FC3, 1.0 / 256);
  EXPECT_LT(cv::norm(a, b, cv::NORM_INF), 1.01);
}

TEST(Image, VolumeIsFiltered) {
  const int sizes[3] = {8, 20, 24};
  cv::Mat v(3, sizes, CV_32FC1);
  cv::randn(v, 100, 5);
  const cv::Mat out = denoise_image(v, Options{});
  ASSERT_EQ(out.dims, 3);
  cv::Scalar mean_in, sd_in, mean_out, sd_out;
  cv::meanStdDev(v.reshape(1, 1), mean_in, sd_in);
  cv::meanStdDev(out.reshape(1, 1), mean_out, sd_out);
  EXPECT_LT(sd_out[0], 0.5 * sd_in[0]);
}

TEST(Image, RefusesEmptyUnsupportedAndTooSmall) {
  EXPECT_THROW(denoise_image(cv::Mat(), Options{}), Error);
  cv::Mat nan(10, 10, CV_32FC3, cv::Scalar::all(1.0));
  nan.at<cv::Vec3f>(4, 5)[2] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(denoise_image(nan, Options{}), Error);
  EXPECT_THROW(denoise_image(cv::Mat(10, 10, CV_64FC1, 0.0), Options{}), Error);
  EXPECT_THROW(denoise_image(cv::Mat(10, 10, CV_8UC(5), cv::Scalar::all(0)), Options{}), Error);
  Options o;
  o.window = {20};
  EXPECT_THROW(denoise_image(cv::Mat(10, 10, CV_8UC3, cv::Scalar::all(0)), o), Error);
}

}  // namespace
}  // namespace aploop::epf

namespace aploop::epf {
namespace {

TEST(NoiseModel, MatchesTheProtocolAndIsDeterministic) {
  cv::Mat clean(200, 300, CV_8UC3, cv::Scalar(100, 120, 140));
  NoiseModel m;
  const cv::Mat a = add_noise(clean, m);
  const cv::Mat b = add_noise(clean, m);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  // sigma 5 plus 4 % of pixels with one of three channels at 0 or 255: the
  // mean squared impulse error over channels and both values is 16579, so
  // RMSE = sqrt(25 + 0.04 / 3 * 16579) = 15.7.
  EXPECT_NEAR(rmse(clean, a), 15.7, 0.5);
  m.seed = 2;
  EXPECT_GT(cv::norm(a, add_noise(clean, m), cv::NORM_INF), 0.0);
  EXPECT_NEAR(psnr(clean, clean + cv::Scalar::all(1)), 20 * std::log10(140.0), 1e-9);
}

TEST(NoiseModel, RefusesNanAndOutOfRangeValuesNamingThem) {
  const cv::Mat clean(4, 4, CV_8UC1, cv::Scalar(100));
  NoiseModel m;
  m.sigma = std::nan("");
  EXPECT_EQ(m.validate(), "noise.sigma = nan: must be >= 0");
  EXPECT_THROW(add_noise(clean, m), Error);
  m = {};
  m.impulses = std::nan("");
  EXPECT_EQ(m.validate(), "noise.impulses = nan: must be in [0, 1]");
  m = {};
  m.high = -1;
  EXPECT_EQ(m.validate(), "noise.high = -1: must be >= low (0)");
  EXPECT_EQ(NoiseModel{}.validate(), "");
}

}  // namespace
}  // namespace aploop::epf
