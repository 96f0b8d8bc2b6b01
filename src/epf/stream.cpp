#include "aploop/epf/stream.hpp"

#include <cmath>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/epf/filter.hpp"

namespace aploop::epf {

StreamFilter::StreamFilter(int channels, const Options& options)
    : channels_(channels), options_(options) {
  if (channels < 1 || channels > 16)
    throw Error("stream: " + std::to_string(channels) + " channels (1..16 supported)");
  options_.threads = 1;  // one short segment per sample: threads would only add latency
  const auto window = options_.resolved_window(1);
  if (window.size() != 1)
    throw Error("window: a stream is 1-D, got " + std::to_string(window.size()) + " sizes");
  if (window[0] < 1) throw Error("window: size " + std::to_string(window[0]) + " < 1");
  window_ = static_cast<std::size_t>(window[0]);
  std::size_t radius = 0;
  if (options_.mode == Mode::kImproved) {
    if (std::isnan(options_.tau) && std::isnan(options_.noise_sigma)) {
      throw Error(
          "stream: automatic tau needs the sensor noise sigma (noise_sigma) or a fixed tau");
    }
    if (std::isnan(options_.value_range)) options_.outlier_floor = 0;
    // The outlier decision at i reads flags of neighbours up to 2 samples
    // away, whose medians read 2 further: the pre-stage reaches 4 samples.
    radius = options_.outlier_stage ? 4 : 0;
  } else if (options_.smooth_kernel > 1 && options_.smooth_sigma > 0) {
    radius = static_cast<std::size_t>(options_.smooth_kernel / 2);
  }
  latency_ = window_ - 1 + radius;
  const std::vector<std::size_t> probe{2 * latency_ + 1};
  require_valid(options_.validate_for(probe));
}

std::vector<float> StreamFilter::evaluate(std::size_t p) const {
  // The batch output at p depends only on samples [p - latency, p + latency];
  // filtering that segment gives the same value (the segment's own mirrored
  // margins never reach p), and at the stream's ends the segment's borders
  // are the stream's borders, mirrored exactly as in the batch filter.
  const std::size_t a = p >= latency_ ? p - latency_ : 0;
  const std::size_t b = std::min(pushed_, p + latency_ + 1);
  if (b - a < window_) {
    throw Error("stream: only " + std::to_string(pushed_) + " samples, fewer than the window (" +
                std::to_string(window_) + ")");
  }
  Array segment({b - a}, channels_);
  for (std::size_t i = a; i < b; ++i) {
    const auto& s = history_[i - first_index_];
    std::copy(s.begin(), s.end(),
              segment.data.begin() + static_cast<std::ptrdiff_t>((i - a) * s.size()));
  }
  const Array out = filter(segment, options_);
  const auto begin =
      out.data.begin() + static_cast<std::ptrdiff_t>((p - a) * static_cast<std::size_t>(channels_));
  return {begin, begin + channels_};
}

std::optional<std::vector<float>> StreamFilter::push(std::span<const float> sample) {
  if (sample.size() != static_cast<std::size_t>(channels_)) {
    throw Error("stream: sample " + std::to_string(pushed_) + " has " +
                std::to_string(sample.size()) + " values, expected " + std::to_string(channels_));
  }
  for (float v : sample) {
    if (!std::isfinite(v))
      throw Error("stream: sample " + std::to_string(pushed_) + " holds NaN/Inf");
  }
  history_.emplace_back(sample.begin(), sample.end());
  ++pushed_;
  if (next_out_ + latency_ >= pushed_) return std::nullopt;
  auto out = evaluate(next_out_++);
  // Keep what later outputs still need: samples from next_out_ - latency on.
  while (first_index_ + latency_ < next_out_ && !history_.empty()) {
    history_.pop_front();
    ++first_index_;
  }
  return out;
}

std::vector<std::vector<float>> StreamFilter::flush() {
  std::vector<std::vector<float>> rest;
  while (next_out_ < pushed_) rest.push_back(evaluate(next_out_++));
  history_.clear();
  first_index_ = next_out_ = pushed_ = 0;
  return rest;
}

}  // namespace aploop::epf
