#include "epf_protocol.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#if APLOOP_HAVE_OPENCV_PHOTO
#include <opencv2/photo.hpp>
#endif

#include "aploop/core/error.hpp"
#include "aploop/core/output.hpp"
#include "aploop/core/stopwatch.hpp"

namespace aploop::bench {

// ---------------------------------------------------------------- random ---

double uniform01(std::mt19937& rng) {
  // mt19937 yields 32 uniform bits; the +0.5 keeps the value in (0, 1) so
  // log() in Box-Muller never sees 0.
  return (static_cast<double>(rng()) + 0.5) / 4294967296.0;
}

double normal01(std::mt19937& rng) {
  const double u1 = uniform01(rng);
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

std::uint32_t uniform_index(std::mt19937& rng, std::uint32_t n) {
  // Rejection keeps the index exactly uniform (a plain modulo is biased).
  const std::uint64_t range = 4294967296ull;
  const std::uint64_t limit = range - range % n;
  for (;;) {
    const std::uint64_t r = rng();
    if (r < limit) return static_cast<std::uint32_t>(r % n);
  }
}

std::vector<std::uint32_t> choose_distinct(std::mt19937& rng, std::uint32_t n,
                                           std::uint32_t count) {
  require(count <= n, "choose_distinct: count > n");
  std::vector<std::uint32_t> all(n);
  for (std::uint32_t i = 0; i < n; ++i) all[i] = i;
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::uint32_t j = i + uniform_index(rng, n - i);
    std::swap(all[i], all[j]);
  }
  all.resize(count);
  std::sort(all.begin(), all.end());
  return all;
}

// -------------------------------------------------------------------- 2-D ---

std::filesystem::path opencv_data_dir() {
  if (const char* dir = std::getenv("APLOOP_OPENCV_DATA"); dir != nullptr && *dir != '\0') {
    return dir;
  }
  return "/usr/share/doc/opencv-doc/examples/data";
}

const std::vector<std::string>& protocol_photo_files() {
  static const std::vector<std::string> files = {"aero1.jpg",     "baboon.jpg", "building.jpg",
                                                 "butterfly.jpg", "fruits.jpg", "home.jpg",
                                                 "messi5.jpg",    "stuff.jpg"};
  return files;
}

std::vector<Photo> load_protocol_photos(cv::Size size) {
  std::vector<Photo> photos;
  const auto dir = opencv_data_dir();
  std::uint32_t index = 0;
  for (const auto& file : protocol_photo_files()) {
    const auto path = dir / file;
    cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
    require(!image.empty(), path.string() +
                                ": cannot read the protocol photo (install Debian's opencv-doc "
                                "package or set APLOOP_OPENCV_DATA)");
    Photo photo;
    photo.name = std::filesystem::path(file).stem().string();
    cv::resize(image, photo.original, size, 0, 0, cv::INTER_AREA);
    // A fixed seed per image (not one stream for all) keeps an image's noise
    // unchanged when the list grows or a program filters only some photos.
    photo.seed = 20'000 + index++;
    photo.noisy = add_protocol_noise(photo.original, photo.seed);
    photos.push_back(std::move(photo));
  }
  return photos;
}

cv::Mat add_protocol_noise(const cv::Mat& image8, std::uint32_t seed, double sigma,
                           double impulse_fraction) {
  require(!image8.empty() && image8.depth() == CV_8U, "add_protocol_noise: need an 8-bit image");
  std::mt19937 rng(seed);
  cv::Mat noisy = image8.clone();
  const int channels = noisy.channels();
  const std::size_t values = noisy.total() * static_cast<std::size_t>(channels);
  CV_Assert(noisy.isContinuous());
  auto* data = noisy.ptr<std::uint8_t>();
  for (std::size_t i = 0; i < values; ++i) {
    const double v = data[i] + sigma * normal01(rng);
    data[i] = cv::saturate_cast<std::uint8_t>(v);  // rounds to nearest, clamps to [0, 255]
  }
  const auto pixels = static_cast<std::uint32_t>(noisy.total());
  const auto count = static_cast<std::uint32_t>(std::lround(impulse_fraction * pixels));
  for (const std::uint32_t p : choose_distinct(rng, pixels, count)) {
    const std::uint32_t c = uniform_index(rng, static_cast<std::uint32_t>(channels));
    const bool salt = uniform_index(rng, 2) == 1;
    data[static_cast<std::size_t>(p) * channels + c] = salt ? 255 : 0;
  }
  return noisy;
}

double rmse(const cv::Mat& original, const cv::Mat& filtered) {
  require(original.size == filtered.size && original.type() == filtered.type(),
          "rmse: images differ in size or type");
  cv::Mat a, b;
  original.convertTo(a, CV_64F);
  filtered.convertTo(b, CV_64F);
  const double sum_sq = cv::norm(a, b, cv::NORM_L2SQR);
  return std::sqrt(sum_sq / static_cast<double>(original.total() * original.channels()));
}

double psnr(const cv::Mat& original, const cv::Mat& filtered) {
  double max_value = 0;
  cv::minMaxLoc(original.reshape(1, 1), nullptr, &max_value);
  const double e = rmse(original, filtered);
  return e == 0 ? std::numeric_limits<double>::infinity() : 20.0 * std::log10(max_value / e);
}

int thesis_window_2d(const cv::Mat& image) {
  // "image size / 150 but at least 10x10": the larger side decides, so the
  // window is square as in the thesis's experiments.
  return std::max(10, std::max(image.cols, image.rows) / 150);
}

cv::Mat peer_gaussian(const cv::Mat& in, double sigma, int ksize) {
  cv::Mat out;
  cv::GaussianBlur(in, out, cv::Size(ksize, ksize), sigma, sigma, cv::BORDER_REFLECT_101);
  return out;
}

cv::Mat peer_bilateral(const cv::Mat& in, double sigma_colour, double sigma_space, int d) {
  cv::Mat out;
  cv::bilateralFilter(in, out, d, sigma_colour, sigma_space, cv::BORDER_REFLECT_101);
  return out;
}

cv::Mat peer_median(const cv::Mat& in, int ksize) {
  cv::Mat out;
  cv::medianBlur(in, out, ksize);
  return out;
}

#if APLOOP_HAVE_OPENCV_PHOTO
cv::Mat peer_nlm(const cv::Mat& in, float h, float h_colour, int template_size, int search_size) {
  cv::Mat out;
  cv::fastNlMeansDenoisingColored(in, out, h, h_colour, template_size, search_size);
  return out;
}
#endif

// -------------------------------------------------------------------- 1-D ---

const SignalSpec& signal_spec(Signal1d signal) {
  // The thesis gives no amplitudes. Rule (stated in bench/epf_table_1d.cpp
  // and docs/benchmarks.md): the peak is fixed by the thesis's "none / Gauss"
  // PSNR (peak = 10 * 10^(PSNR/20) at sigma 10: 130 / 120 / 100), impulses
  // are the signal's own minimum and maximum, and the range is chosen so the
  // "none / s&p" RMSE matches (15.2 / 14.1 / 12.9).
  static const SignalSpec kAlternating{"alternating line", 34.0, 130.0, 34.0, 130.0};
  static const SignalSpec kSawtooth{"sawtooth", 11.0, 120.0, 11.0, 120.0};
  static const SignalSpec kSinusoid{"sinusoid", 6.0, 100.0, 6.0, 100.0};
  switch (signal) {
    case Signal1d::kAlternating:
      return kAlternating;
    case Signal1d::kSawtooth:
      return kSawtooth;
    case Signal1d::kSinusoid:
      return kSinusoid;
  }
  return kSinusoid;
}

const char* noise_name(Noise1d noise) {
  switch (noise) {
    case Noise1d::kGauss:
      return "Gauss";
    case Noise1d::kSaltPepper:
      return "s&p";
    case Noise1d::kBoth:
      return "both";
  }
  return "?";
}

std::vector<double> make_signal(Signal1d signal, std::size_t n) {
  const SignalSpec& s = signal_spec(signal);
  std::vector<double> f(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i);
    double unit = 0;  // in [0, 1]
    switch (signal) {
      case Signal1d::kAlternating:
        unit = (i / 100) % 2 == 0 ? 0.0 : 1.0;
        break;
      case Signal1d::kSawtooth:
        // x - floor_100(x) takes the values 0..99; /99 puts the last one on `high`.
        unit = (x - 100.0 * std::floor(x / 100.0)) / 99.0;
        break;
      case Signal1d::kSinusoid:
        unit = 0.5 + 0.5 * std::sin(2.0 * std::numbers::pi * x / 250.0);
        break;
    }
    f[i] = s.low + (s.high - s.low) * unit;
  }
  return f;
}

std::vector<double> add_noise_1d(std::span<const double> clean, Signal1d signal, Noise1d noise,
                                 std::mt19937& rng, double sigma, double impulse_fraction) {
  const SignalSpec& s = signal_spec(signal);
  std::vector<double> x(clean.begin(), clean.end());
  if (noise == Noise1d::kGauss || noise == Noise1d::kBoth) {
    for (double& v : x) v += sigma * normal01(rng);
  }
  if (noise == Noise1d::kSaltPepper || noise == Noise1d::kBoth) {
    const auto n = static_cast<std::uint32_t>(x.size());
    const auto count = static_cast<std::uint32_t>(std::lround(impulse_fraction * n));
    for (const std::uint32_t i : choose_distinct(rng, n, count)) {
      x[i] = uniform_index(rng, 2) == 1 ? s.impulse_high : s.impulse_low;
    }
  }
  return x;
}

double rmse(std::span<const double> original, std::span<const double> filtered) {
  require(original.size() == filtered.size() && !original.empty(), "rmse: length mismatch");
  double sum = 0;
  for (std::size_t i = 0; i < original.size(); ++i) {
    const double d = original[i] - filtered[i];
    sum += d * d;
  }
  return std::sqrt(sum / static_cast<double>(original.size()));
}

double psnr(std::span<const double> original, std::span<const double> filtered) {
  const double max_value = *std::max_element(original.begin(), original.end());
  const double e = rmse(original, filtered);
  return e == 0 ? std::numeric_limits<double>::infinity() : 20.0 * std::log10(max_value / e);
}

std::ptrdiff_t mirror_index(std::ptrdiff_t i, std::ptrdiff_t n) {
  if (n == 1) return 0;
  const std::ptrdiff_t period = 2 * (n - 1);
  i %= period;
  if (i < 0) i += period;
  return i < n ? i : period - i;
}

std::vector<double> peer_gaussian_1d(std::span<const double> x, int ksize, double sigma) {
  require(ksize >= 1 && ksize % 2 == 1, "peer_gaussian_1d: ksize must be odd");
  const int r = ksize / 2;
  std::vector<double> k(ksize);
  double sum = 0;
  for (int j = -r; j <= r; ++j) sum += k[j + r] = std::exp(-0.5 * j * j / (sigma * sigma));
  for (double& v : k) v /= sum;
  const auto n = static_cast<std::ptrdiff_t>(x.size());
  std::vector<double> y(x.size());
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    double acc = 0;
    for (int j = -r; j <= r; ++j) acc += k[j + r] * x[mirror_index(i + j, n)];
    y[i] = acc;
  }
  return y;
}

std::vector<double> peer_bilateral_1d(std::span<const double> x, double sigma_colour,
                                      double sigma_space, int radius) {
  if (radius < 0) radius = static_cast<int>(std::lround(1.5 * sigma_space));
  std::vector<double> spatial(2 * radius + 1);
  for (int j = -radius; j <= radius; ++j) {
    spatial[j + radius] = std::exp(-0.5 * j * j / (sigma_space * sigma_space));
  }
  const double colour_coeff = -0.5 / (sigma_colour * sigma_colour);
  const auto n = static_cast<std::ptrdiff_t>(x.size());
  std::vector<double> y(x.size());
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    double acc = 0, norm = 0;
    for (int j = -radius; j <= radius; ++j) {
      const double v = x[mirror_index(i + j, n)];
      const double d = v - x[i];
      const double w = spatial[j + radius] * std::exp(colour_coeff * d * d);
      acc += w * v;
      norm += w;
    }
    y[i] = acc / norm;  // norm >= 1 (the centre sample has weight 1)
  }
  return y;
}

std::vector<double> peer_median_1d(std::span<const double> x, int ksize) {
  require(ksize >= 1 && ksize % 2 == 1, "peer_median_1d: ksize must be odd");
  const int r = ksize / 2;
  const auto n = static_cast<std::ptrdiff_t>(x.size());
  std::vector<double> y(x.size()), w(ksize);
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    for (int j = -r; j <= r; ++j) w[j + r] = x[mirror_index(i + j, n)];
    std::nth_element(w.begin(), w.begin() + r, w.end());
    y[i] = w[r];
  }
  return y;
}

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

double Score::mean_rmse() const { return mean_of(rmse); }
double Score::mean_psnr() const { return mean_of(psnr); }
double Score::mean_ms() const { return mean_of(ms); }

Score score_photos(const std::vector<Photo>& photos,
                   const std::function<cv::Mat(const cv::Mat&)>& filter,
                   const std::function<void()>& on_done) {
  Score s;
  for (const auto& p : photos) {
    const Stopwatch watch;
    const cv::Mat out = filter(p.noisy);
    s.ms.push_back(watch.elapsed_ms());
    s.rmse.push_back(rmse(p.original, out));
    s.psnr.push_back(psnr(p.original, out));
    if (on_done) on_done();
  }
  return s;
}

void write_png(const std::filesystem::path& path, const cv::Mat& image) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    // Level 9: the figures are committed to docs/img, size matters more than time.
    require(cv::imwrite(tmp.string(), image, {cv::IMWRITE_PNG_COMPRESSION, 9}),
            path.string() + ": cannot write PNG");
  });
}

cv::Mat labelled(const cv::Mat& image, const std::string& text, int strip) {
  cv::Mat bgr;
  if (image.channels() == 1) {
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  } else {
    bgr = image;
  }
  cv::Mat out(bgr.rows + strip, bgr.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  bgr.copyTo(out(cv::Rect(0, strip, bgr.cols, bgr.rows)));
  cv::putText(out, text, cv::Point(6, strip - 8), cv::FONT_HERSHEY_SIMPLEX, 0.55,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return out;
}

double process_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

}  // namespace aploop::bench
