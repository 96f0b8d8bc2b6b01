#pragma once
// Helpers shared by the EPF tests.

#include <cctype>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include "aploop/epf/array.hpp"
#include "kernels.hpp"

namespace aploop::epf::testing {

/// Runs the SIMD kernels on one Highway target for a scope (a test), then
/// returns to the best one: the property tests run once per target the CPU
/// supports and the kernels were compiled for (detail::available_targets()).
class ScopedHighwayTarget {
 public:
  explicit ScopedHighwayTarget(std::int64_t target) { detail::force_target_for_test(target); }
  ~ScopedHighwayTarget() { detail::force_target_for_test(0); }
  ScopedHighwayTarget(const ScopedHighwayTarget&) = delete;
  ScopedHighwayTarget& operator=(const ScopedHighwayTarget&) = delete;
};

/// A test-name part for a target ("AVX2", "EMU128").
inline std::string target_label(std::int64_t target) {
  std::string name = detail::target_name(target);
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

inline Array random_array(std::vector<std::size_t> shape, int channels, unsigned seed, float lo = 0,
                          float hi = 255) {
  Array a(std::move(shape), channels);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(lo, hi);
  for (auto& v : a.data) v = u(rng);
  return a;
}

/// Piecewise-constant image (two regions split by a vertical edge) plus
/// Gaussian noise and optional impulses.
inline Array noisy_step(std::size_t rows, std::size_t cols, int channels, float sigma,
                        double impulses, unsigned seed, Array* clean = nullptr) {
  Array a({rows, cols}, channels);
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0, sigma);
  std::uniform_real_distribution<double> u(0, 1);
  Array c = a;
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t x = 0; x < cols; ++x) {
      for (int ch = 0; ch < channels; ++ch) {
        const std::size_t i =
            (r * cols + x) * static_cast<std::size_t>(channels) + static_cast<std::size_t>(ch);
        const float v = x < cols / 2 ? 60.0f + 10.0f * static_cast<float>(ch) : 180.0f;
        c.data[i] = v;
        float noisy = v + n(rng);
        if (u(rng) < impulses) noisy = u(rng) < 0.5 ? 0.0f : 255.0f;
        a.data[i] = noisy;
      }
    }
  }
  if (clean) *clean = c;
  return a;
}

inline double rmse(const Array& a, const Array& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.data.size(); ++i) {
    const double d = static_cast<double>(a.data[i]) - b.data[i];
    s += d * d;
  }
  return std::sqrt(s / static_cast<double>(a.data.size()));
}

}  // namespace aploop::epf::testing
