#include "aploop/sim/texture.hpp"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "aploop/core/error.hpp"
#include "aploop/core/log.hpp"

namespace aploop::sim {

Texture::Texture(const cv::Mat& image, std::string name) : name_(std::move(name)) {
  require(!image.empty(), "texture '" + name_ + "' is empty");
  cv::Mat grey = image;
  if (grey.channels() == 3) cv::cvtColor(grey, grey, cv::COLOR_BGR2GRAY);
  cv::Mat f;
  grey.convertTo(f, CV_32F, grey.depth() == CV_8U ? 1.0 / 255.0 : 1.0);
  levels_.push_back(f);
  while (levels_.back().cols > 4 && levels_.back().rows > 4) {
    cv::Mat next;
    cv::pyrDown(levels_.back(), next);  // Gaussian 5x5 then decimate
    levels_.push_back(next);
  }
}

float Texture::bilinear(const cv::Mat& img, double u, double v) const {
  // Mirrored repeat: period 2w, reflect the second half (seamless tiling).
  auto wrap = [](double x, int n) {
    const double period = 2.0 * n;
    double m = std::fmod(x, period);
    if (m < 0) m += period;
    return m < n ? m : period - m - 1e-9;
  };
  const double x = wrap(u - 0.5, img.cols), y = wrap(v - 0.5, img.rows);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, img.cols - 1), y1 = std::min(y0 + 1, img.rows - 1);
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const float* r0 = img.ptr<float>(y0);
  const float* r1 = img.ptr<float>(y1);
  return (r0[x0] * (1 - fx) + r0[x1] * fx) * (1 - fy) + (r1[x0] * (1 - fx) + r1[x1] * fx) * fy;
}

float Texture::sample(double u, double v, double footprint) const {
  const double level =
      std::clamp(std::log2(std::max(footprint, 1.0)), 0.0, static_cast<double>(levels_.size() - 1));
  const int l0 = static_cast<int>(level);
  const int l1 = std::min(l0 + 1, static_cast<int>(levels_.size()) - 1);
  const float f = static_cast<float>(level - l0);
  const double s0 = std::ldexp(1.0, -l0), s1 = std::ldexp(1.0, -l1);
  const float a = bilinear(levels_[l0], u * s0, v * s0);
  if (f == 0.0f || l0 == l1) return a;
  return a * (1 - f) + bilinear(levels_[l1], u * s1, v * s1) * f;
}

cv::Mat value_noise(int size, unsigned seed, int octaves, int base_cells) {
  // Fractal sum of periodic value-noise octaves (amplitude halves, frequency
  // doubles), smoothstep-interpolated lattice values: tileable fBm.
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uni(0.f, 1.f);
  cv::Mat acc(size, size, CV_32F, cv::Scalar(0));
  float amplitude = 1.f, total = 0.f;
  for (int o = 0, cells = base_cells; o < octaves; ++o, cells *= 2, amplitude *= 0.55f) {
    cv::Mat lattice(cells, cells, CV_32F);
    for (int i = 0; i < cells * cells; ++i) lattice.at<float>(i) = uni(rng);
    for (int y = 0; y < size; ++y) {
      float* row = acc.ptr<float>(y);
      const double gy = static_cast<double>(y) * cells / size;
      const int y0 = static_cast<int>(gy) % cells, y1 = (y0 + 1) % cells;
      double ty = gy - std::floor(gy);
      ty = ty * ty * (3 - 2 * ty);
      for (int x = 0; x < size; ++x) {
        const double gx = static_cast<double>(x) * cells / size;
        const int x0 = static_cast<int>(gx) % cells, x1 = (x0 + 1) % cells;
        double tx = gx - std::floor(gx);
        tx = tx * tx * (3 - 2 * tx);
        const double a = lattice.at<float>(y0, x0) * (1 - tx) + lattice.at<float>(y0, x1) * tx;
        const double b = lattice.at<float>(y1, x0) * (1 - tx) + lattice.at<float>(y1, x1) * tx;
        row[x] += amplitude * static_cast<float>(a * (1 - ty) + b * ty);
      }
    }
    total += amplitude;
  }
  cv::Mat out;
  acc.convertTo(out, CV_8U, 255.0 / total);
  cv::normalize(out, out, 10, 245, cv::NORM_MINMAX);
  return out;
}

cv::Mat brick_pattern(int size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> shade(90, 200);
  cv::Mat img(size, size, CV_8U, cv::Scalar(60));
  const int bh = size / 16, bw = size / 8;
  for (int r = 0; r < 16; ++r) {
    const int off = (r % 2) * bw / 2;
    for (int c = -1; c < 9; ++c) {
      const cv::Rect brick(c * bw + off + 2, r * bh + 2, bw - 4, bh - 4);
      cv::rectangle(img, brick & cv::Rect(0, 0, size, size), cv::Scalar(shade(rng)), cv::FILLED);
    }
  }
  cv::Mat noise = value_noise(size, seed + 1, 5, 16);
  cv::addWeighted(img, 0.75, noise, 0.25, 0, img);
  return img;
}

cv::Mat tile_pattern(int size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> shade(120, 230);
  cv::Mat img(size, size, CV_8U, cv::Scalar(40));
  const int n = 8, t = size / n;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      cv::rectangle(img, cv::Rect(c * t + 3, r * t + 3, t - 6, t - 6), cv::Scalar(shade(rng)),
                    cv::FILLED);
  cv::Mat noise = value_noise(size, seed + 7, 6, 8);
  cv::addWeighted(img, 0.7, noise, 0.3, 0, img);
  return img;
}

cv::Mat window_facade(int size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> glass(20, 120), wall(150, 210);
  cv::Mat img(size, size, CV_8U, cv::Scalar(wall(rng)));
  const int cols = 6, rows = 8, cw = size / cols, rh = size / rows;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const cv::Rect w(c * cw + cw / 5, r * rh + rh / 4, cw * 3 / 5, rh / 2);
      cv::rectangle(img, w, cv::Scalar(glass(rng)), cv::FILLED);
      cv::rectangle(img, w, cv::Scalar(235), 2);
    }
  cv::Mat noise = value_noise(size, seed + 3, 6, 8);
  cv::addWeighted(img, 0.8, noise, 0.2, 0, img);
  return img;
}

std::filesystem::path default_photo_dir() { return "/usr/share/doc/opencv-doc/examples/data"; }

std::shared_ptr<Texture> photo_texture(const std::string& file, unsigned seed, bool* fallback) {
  cv::Mat img = cv::imread((default_photo_dir() / file).string(), cv::IMREAD_GRAYSCALE);
  if (fallback) *fallback = img.empty();
  if (img.empty()) {
    APLOOP_LOG(debug, "sim: texture " + (default_photo_dir() / file).string() +
                          " not found (package opencv-doc), using a procedural one");
    return std::make_shared<Texture>(value_noise(512, seed), file + " (procedural)");
  }
  cv::resize(img, img, cv::Size(512, 512), 0, 0, cv::INTER_AREA);
  cv::Mat noise = value_noise(512, seed, 4, 32);  // fine grain at the small scales
  cv::addWeighted(img, 0.85, noise, 0.15, 0, img);
  return std::make_shared<Texture>(img, file);
}

}  // namespace aploop::sim
