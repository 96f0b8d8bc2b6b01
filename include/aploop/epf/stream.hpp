#pragma once
// Streaming 1-D EPF for sensor data on a robot: push one multi-channel
// sample, get filtered samples back after a fixed delay. The output equals
// the batch filter() of the whole stream sample for sample (the stream start
// and end are mirrored exactly like the batch borders), so a log filtered
// offline matches what the robot saw online.

#include <cstddef>
#include <deque>
#include <optional>
#include <span>
#include <vector>

#include "aploop/epf/options.hpp"

namespace aploop::epf {

class StreamFilter {
 public:
  /// `channels` values per sample. Automatic tau (NaN) needs a noise level:
  /// the stream filter uses `noise_sigma` (> 0) instead of estimating it from
  /// data it has not seen. Throws aploop::Error on invalid options.
  StreamFilter(int channels, const Options& options, double noise_sigma = 0);

  /// Pushes one sample (`channels` values, finite). Returns the filtered
  /// sample `latency()` samples back, once that many have arrived.
  std::optional<std::vector<float>> push(std::span<const float> sample);

  /// Ends the stream: returns the remaining filtered samples (mirroring the
  /// end as the batch filter does) and resets the filter.
  std::vector<std::vector<float>> flush();

  /// Delay in samples between a pushed sample and its filtered output.
  [[nodiscard]] std::size_t latency() const { return latency_; }
  [[nodiscard]] double tau() const { return tau_; }

 private:
  std::vector<float> evaluate(std::size_t p, std::size_t known, bool at_end) const;
  int channels_;
  Options options_;
  double tau_;
  std::size_t latency_;
  std::size_t first_index_ = 0;  // stream index of history_.front()
  std::size_t next_out_ = 0;     // next stream index to output
  std::size_t pushed_ = 0;
  std::deque<std::vector<float>> history_;
};

}  // namespace aploop::epf
