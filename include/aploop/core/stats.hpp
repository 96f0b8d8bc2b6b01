#pragma once
// Robust statistics shared by the pipelines, the evaluation and the benchmarks.

#include <span>

namespace aploop {

/// Median (mean of the two middle values for an even count); NaN when empty.
double median(std::span<const double> values);
/// Median absolute deviation from the median (unscaled); NaN when empty.
double median_absolute_deviation(std::span<const double> values);
/// 1.4826 * MAD: a robust estimate of a Gaussian's sigma.
double robust_sigma(std::span<const double> values);
/// Linear-interpolated percentile, p in [0, 100]; NaN when empty.
double percentile(std::span<const double> values, double p);

}  // namespace aploop
