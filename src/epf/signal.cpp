#include "aploop/epf/signal.hpp"

#include "aploop/core/error.hpp"

namespace aploop::epf {

std::vector<std::vector<double>> denoise_signal(const std::vector<std::vector<double>>& channels,
                                                const Options& options, Summary* summary) {
  if (channels.empty()) throw Error("signal: no channels");
  const std::size_t n = channels[0].size();
  for (std::size_t c = 1; c < channels.size(); ++c) {
    if (channels[c].size() != n) {
      throw Error("signal: channel " + std::to_string(c) + " has " +
                  std::to_string(channels[c].size()) + " samples, channel 0 has " +
                  std::to_string(n));
    }
  }
  if (n == 0) throw Error("signal: no samples");
  Array in({n}, static_cast<int>(channels.size()));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < channels.size(); ++c) {
      in.data[i * channels.size() + c] = static_cast<float>(channels[c][i]);
    }
  }
  const Array out = filter(in, options, summary);
  std::vector<std::vector<double>> result(channels.size(), std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < channels.size(); ++c)
      result[c][i] = out.data[i * channels.size() + c];
  }
  return result;
}

}  // namespace aploop::epf
