#pragma once
// Planar entry point of the EPF core, for front ends that already hold one
// plane per channel (cv::Mat images): it skips the interleave round trip.

#include <vector>

#include "aploop/epf/filter.hpp"
#include "planes.hpp"

namespace aploop::epf::detail {

/// Filters finite planes (the caller guarantees finiteness, e.g. integer
/// images) of `shape`; returns the output planes.
std::vector<Plane> filter_planes(std::vector<Plane> planes, const std::vector<std::size_t>& shape,
                                 const Options& options, Summary* summary);

}  // namespace aploop::epf::detail
