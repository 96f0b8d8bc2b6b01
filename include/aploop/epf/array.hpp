#pragma once
// The N-d sample container the EPF core works on: a dense row-major array of
// `shape` (last axis fastest) with `channels` interleaved values per sample.
// 1-D signal: shape {n}; image: {rows, cols}; volume: {depth, rows, cols}.

#include <cstddef>
#include <numeric>
#include <string>
#include <vector>

namespace aploop::epf {

struct Array {
  std::vector<std::size_t> shape;  ///< Extent per axis, outermost first.
  int channels = 1;                ///< Values per sample (e.g. 3 for RGB, 6 for an IMU).
  std::vector<float> data;         ///< samples() * channels values, channels interleaved.

  Array() = default;
  Array(std::vector<std::size_t> shape_, int channels_)
      : shape(std::move(shape_)), channels(channels_), data(samples() * channels_, 0.0f) {}

  [[nodiscard]] std::size_t samples() const {
    return shape.empty() ? 0
                         : std::accumulate(shape.begin(), shape.end(), std::size_t{1},
                                           [](std::size_t a, std::size_t b) { return a * b; });
  }
  [[nodiscard]] std::size_t dims() const { return shape.size(); }
  /// "480x320x3" style description for messages.
  [[nodiscard]] std::string describe() const;
};

}  // namespace aploop::epf
