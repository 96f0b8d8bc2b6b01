#pragma once
// The one N-d EPF core. Image, signal and stream front ends are thin layers
// over filter(); they all give the same numbers for the same samples.

#include <cstddef>
#include <string>

#include "aploop/epf/array.hpp"
#include "aploop/epf/options.hpp"

namespace aploop::epf {

/// What a filter run did (Ceres-style summary).
struct Summary {
  double tau = 0;           ///< Threshold actually used.
  double noise_sigma = 0;   ///< Estimated per-channel noise sigma (improved mode; 0 otherwise).
  std::size_t windows = 0;  ///< Number of windows (= samples).
  std::size_t edge_windows = 0;  ///< Windows classified as colour edge (delta_m > tau).
  std::size_t outliers = 0;      ///< Channel values replaced by the outlier stage (improved mode).
  double milliseconds = 0;       ///< Wall time of the call.
  [[nodiscard]] std::string brief() const;  ///< One line for logs.
};

/// Filters `in` into a new array of the same shape. Throws aploop::Error if
/// the options are invalid for the data (message names the field) or if the
/// data hold NaN/Inf.
Array filter(const Array& in, const Options& options, Summary* summary = nullptr);

/// Robust per-channel noise sigma of `in` (median absolute deviation of a
/// second-difference residual along the last axis; Immerkaer-style, robust to
/// impulses). Used for the automatic tau of the improved mode.
double estimate_noise_sigma(const Array& in);

}  // namespace aploop::epf
