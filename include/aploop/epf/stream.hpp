#pragma once
// Streaming 1-D EPF for sensor data on a robot: push one multi-channel
// sample, get filtered samples back after a fixed delay. The output equals
// the batch filter() of the whole stream sample for sample (the stream start
// and end are mirrored exactly like the batch borders), so a log filtered
// offline matches what the robot saw online.
//
// The delay is the filter's reach, not half a window: the output at p
// depends on every window containing p, the last of which ends k - 1
// samples later, plus the radius r of the pre-stage (Gaussian kernel in the
// reference mode: 2; outlier stage of the improved mode: 4): latency =
// k - 1 + r. For N = 11 that is 12 or 14 samples, 60 or 70 ms at 200 Hz.

#include <cstddef>
#include <deque>
#include <optional>
#include <span>
#include <vector>

#include "aploop/epf/options.hpp"

namespace aploop::epf {

class StreamFilter {
 public:
  /// `channels` values per sample. The improved mode cannot estimate the
  /// noise from data it has not seen: give a fixed `options.tau` or the
  /// sensor's noise sigma (`options.noise_sigma`, e.g. from its datasheet).
  /// Without `options.value_range` the outlier floor is 0. Throws
  /// aploop::Error on invalid options.
  StreamFilter(int channels, const Options& options);

  /// Pushes one sample (`channels` values, finite). Returns the filtered
  /// sample `latency()` samples back, once that many have arrived.
  std::optional<std::vector<float>> push(std::span<const float> sample);

  /// Ends the stream: returns the remaining filtered samples (mirroring the
  /// end as the batch filter does) and resets the filter.
  std::vector<std::vector<float>> flush();

  /// Delay in samples between a pushed sample and its filtered output.
  [[nodiscard]] std::size_t latency() const { return latency_; }

 private:
  [[nodiscard]] std::vector<float> evaluate(std::size_t p) const;
  int channels_;
  Options options_;
  std::size_t window_;
  std::size_t latency_;
  std::size_t first_index_ = 0;  // stream index of history_.front()
  std::size_t next_out_ = 0;     // next stream index to output
  std::size_t pushed_ = 0;
  std::deque<std::vector<float>> history_;
};

}  // namespace aploop::epf
