#include "aploop/core/stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "aploop/core/error.hpp"

namespace aploop {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double median_in_place(std::vector<double>& v) {
  if (v.empty()) return kNaN;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}
}  // namespace

double median(std::span<const double> values) {
  std::vector<double> v(values.begin(), values.end());
  return median_in_place(v);
}

double median_absolute_deviation(std::span<const double> values) {
  const double m = median(values);
  std::vector<double> d;
  d.reserve(values.size());
  for (double x : values) d.push_back(std::abs(x - m));
  return median_in_place(d);
}

double robust_sigma(std::span<const double> values) {
  return 1.4826 * median_absolute_deviation(values);
}

double percentile(std::span<const double> values, double p) {
  APLOOP_CHECK(p >= 0.0 && p <= 100.0, "percentile out of [0, 100]");
  if (values.empty()) return kNaN;
  std::vector<double> v(values.begin(), values.end());
  std::sort(v.begin(), v.end());
  const double pos = p / 100.0 * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace aploop
