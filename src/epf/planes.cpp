#include "planes.hpp"

#include <algorithm>
#include <cmath>

#include "aploop/core/error.hpp"
#include "grid.hpp"
#include "kernels.hpp"

namespace aploop::epf::detail {

std::vector<Plane> split_channels(const Array& in) {
  const std::size_t n = in.samples();
  std::vector<Plane> planes;
  for (int c = 0; c < in.channels; ++c) planes.emplace_back(n);
  std::vector<float*> ptr;
  for (auto& p : planes) ptr.push_back(p.data());
  deinterleave(in.data.data(), n, in.channels, ptr.data());
  return planes;
}

Array merge_channels(const std::vector<Plane>& planes, const std::vector<std::size_t>& shape) {
  Array out(shape, static_cast<int>(planes.size()));
  std::vector<const float*> ptr;
  for (const auto& p : planes) ptr.push_back(p.data());
  interleave(ptr.data(), out.samples(), static_cast<int>(planes.size()), out.data.data());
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
  if (inner == 1) {
    // Along the contiguous axis: mirror the line into a padded buffer once,
    // then the tap loop runs over contiguous memory and vectorises.
    std::vector<float> line(static_cast<std::size_t>(n + 2 * r));
    for (std::size_t o = 0; o < outer; ++o) {
      const float* in = plane.data() + o * static_cast<std::size_t>(n);
      float* dst = out.data() + o * static_cast<std::size_t>(n);
      for (std::ptrdiff_t i = -r; i < n + r; ++i)
        line[static_cast<std::size_t>(i + r)] = in[mirror(i, n)];
      for (std::size_t t = 0; t < kernel.size(); ++t) {
        const float w = kernel[t];
        const float* src = line.data() + t;
        for (std::ptrdiff_t i = 0; i < n; ++i) dst[i] += w * src[i];
      }
    }
    return out;
  }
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
  for (std::size_t i = 0; i < w.size(); ++i) {
    const double x = static_cast<double>(i) - r;
    sum += w[i] = std::exp(-0.5 * x * x / (sigma * sigma));
  }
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
  const std::size_t dims = shape.size();
  std::vector<std::size_t> axes;  // axes long enough for a second difference
  for (std::size_t d = 0; d < dims; ++d) {
    if (shape[d] >= 3) axes.push_back(d);
  }
  if (axes.empty() || plane.empty()) return 0.0;
  std::vector<std::size_t> stride(dims, 1);
  for (std::size_t d = dims - 1; d-- > 0;) stride[d] = stride[d + 1] * shape[d + 1];
  // The separable stencil [1 -2 1] over the long axes: 3^A taps, as flat
  // offsets, evaluated only where it needs no mirroring (interior samples).
  std::vector<std::ptrdiff_t> tap_offset{0};
  std::vector<float> tap_weight{1.0f};
  for (const std::size_t d : axes) {
    std::vector<std::ptrdiff_t> off;
    std::vector<float> wt;
    for (std::size_t t = 0; t < tap_offset.size(); ++t) {
      for (int o = -1; o <= 1; ++o) {
        off.push_back(tap_offset[t] + o * static_cast<std::ptrdiff_t>(stride[d]));
        wt.push_back(tap_weight[t] * (o == 0 ? -2.0f : 1.0f));
      }
    }
    tap_offset = std::move(off);
    tap_weight = std::move(wt);
  }
  // The median of about 2^14 residuals on a fixed stride has a standard
  // error near 1 %; evaluating the stencil only there keeps this cheap.
  std::size_t interior = 1;
  for (std::size_t d = 0; d < dims; ++d) interior *= shape[d] >= 3 ? shape[d] - 2 : shape[d];
  const std::size_t step = std::max<std::size_t>(1, interior >> 14);
  std::vector<float> a;
  a.reserve(interior / step + 1);
  for (std::size_t k = 0; k < interior; k += step) {
    std::size_t rem = k;
    std::size_t at = 0;
    for (std::size_t d = dims; d-- > 0;) {
      const std::size_t ext = shape[d] >= 3 ? shape[d] - 2 : shape[d];
      at += (rem % ext + (shape[d] >= 3 ? 1 : 0)) * stride[d];
      rem /= ext;
    }
    float r = 0;
    for (std::size_t t = 0; t < tap_offset.size(); ++t) {
      r += tap_weight[t] *
           plane[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(at) + tap_offset[t])];
    }
    a.push_back(std::abs(r));
  }
  auto mid = a.begin() + static_cast<std::ptrdiff_t>(a.size() / 2);
  std::nth_element(a.begin(), mid, a.end());
  return 1.4826 * static_cast<double>(*mid) /
         std::sqrt(std::pow(6.0, static_cast<double>(axes.size())));
}

}  // namespace aploop::epf::detail
