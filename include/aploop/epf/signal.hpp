#pragma once
// 1-D front end: a multi-channel signal (e.g. a 6-axis IMU log) stored as
// one vector per channel.

#include <vector>

#include "aploop/epf/filter.hpp"

namespace aploop::epf {

/// channels[c][i] = value of channel c at sample i; all channels equally long.
/// Returns the filtered channels. Throws aploop::Error on ragged channels,
/// NaN/Inf, or a window larger than the signal.
std::vector<std::vector<double>> denoise_signal(const std::vector<std::vector<double>>& channels,
                                                const Options& options, Summary* summary = nullptr);

}  // namespace aploop::epf
