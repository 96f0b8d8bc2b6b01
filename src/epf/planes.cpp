#include "planes.hpp"

#include <algorithm>
#include <cmath>

#include "aploop/core/error.hpp"
#include "grid.hpp"

namespace aploop::epf::detail {

std::vector<Plane> split_channels(const Array& in) {
  const std::size_t n = in.samples();
  const auto C = static_cast<std::size_t>(in.channels);
  std::vector<Plane> planes(C, Plane(n));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < C; ++c) planes[c][i] = in.data[i * C + c];
  }
  return planes;
}

Array merge_channels(const std::vector<Plane>& planes, const std::vector<std::size_t>& shape) {
  Array out(shape, static_cast<int>(planes.size()));
  const std::size_t n = out.samples();
  const std::size_t C = planes.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < C; ++c) out.data[i * C + c] = planes[c][i];
  }
  return out;
}

void require_finite(const Array& in) {
  for (std::size_t i = 0; i < in.data.size(); ++i) {
    if (!std::isfinite(in.data[i])) {
      throw Error("data: sample " + std::to_string(i / static_cast<std::size_t>(in.channels)) +
                  " channel " + std::to_string(i % static_cast<std::size_t>(in.channels)) + " is " +
                  (std::isnan(in.data[i]) ? "NaN" : "Inf"));
    }
  }
}

Plane convolve_axis(const Plane& plane, const std::vector<std::size_t>& shape, std::size_t axis,
                    const std::vector<float>& kernel) {
  std::size_t outer = 1;
  std::size_t inner = 1;
  for (std::size_t d = 0; d < axis; ++d) outer *= shape[d];
  for (std::size_t d = axis + 1; d < shape.size(); ++d) inner *= shape[d];
  const auto n = static_cast<std::ptrdiff_t>(shape[axis]);
  const auto r = static_cast<std::ptrdiff_t>(kernel.size() / 2);
  Plane out(plane.size(), 0.0f);
  for (std::size_t o = 0; o < outer; ++o) {
    const float* in = plane.data() + o * static_cast<std::size_t>(n) * inner;
    float* dst = out.data() + o * static_cast<std::size_t>(n) * inner;
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      float* row = dst + static_cast<std::size_t>(i) * inner;
      for (std::ptrdiff_t t = -r; t <= r; ++t) {
        const float w = kernel[static_cast<std::size_t>(t + r)];
        const float* src = in + static_cast<std::size_t>(mirror(i + t, n)) * inner;
        for (std::size_t x = 0; x < inner; ++x) row[x] += w * src[x];  // contiguous: vectorises
      }
    }
  }
  return out;
}

std::vector<float> gaussian_kernel(int size, double sigma) {
  std::vector<float> k(static_cast<std::size_t>(size), 0.0f);
  const int r = size / 2;
  if (sigma <= 0) {
    k[static_cast<std::size_t>(r)] = 1.0f;
    return k;
  }
  double sum = 0;
  std::vector<double> w(static_cast<std::size_t>(size));
  for (int i = -r; i <= r; ++i)
    sum += w[static_cast<std::size_t>(i + r)] = std::exp(-0.5 * i * i / (sigma * sigma));
  for (std::size_t i = 0; i < w.size(); ++i) k[i] = static_cast<float>(w[i] / sum);
  return k;
}

Plane gaussian_smooth(const Plane& plane, const std::vector<std::size_t>& shape, int size,
                      double sigma) {
  if (size <= 1 || sigma <= 0) return plane;
  const auto kernel = gaussian_kernel(size, sigma);
  Plane out = plane;
  for (std::size_t axis = 0; axis < shape.size(); ++axis) {
    if (shape[axis] > 1) out = convolve_axis(out, shape, axis, kernel);
  }
  return out;
}

double plane_noise_sigma(const Plane& plane, const std::vector<std::size_t>& shape) {
  Plane r = plane;
  int axes = 0;
  for (std::size_t axis = 0; axis < shape.size(); ++axis) {
    if (shape[axis] < 3) continue;
    r = convolve_axis(r, shape, axis, {1.0f, -2.0f, 1.0f});
    ++axes;
  }
  if (axes == 0 || r.empty()) return 0.0;
  const std::size_t step = std::max<std::size_t>(1, r.size() >> 18);
  std::vector<float> a;
  a.reserve(r.size() / step + 1);
  for (std::size_t i = 0; i < r.size(); i += step) a.push_back(std::abs(r[i]));
  auto mid = a.begin() + static_cast<std::ptrdiff_t>(a.size() / 2);
  std::nth_element(a.begin(), mid, a.end());
  return 1.4826 * static_cast<double>(*mid) / std::sqrt(std::pow(6.0, axes));
}

}  // namespace aploop::epf::detail
