#pragma once
// Channel-plane helpers shared by the EPF pipelines: split/merge interleaved
// samples, separable convolution with mirrored borders, robust noise level.

#include <cstddef>
#include <vector>

#include "aploop/epf/array.hpp"
#include "recycling_allocator.hpp"

namespace aploop::epf::detail {

using Plane = std::vector<float, RecyclingAllocator<float>>;

/// Interleaved samples -> one unpadded plane per channel.
std::vector<Plane> split_channels(const Array& in);
/// Planes -> interleaved array of `shape`.
Array merge_channels(const std::vector<Plane>& planes, const std::vector<std::size_t>& shape);

/// Throws aploop::Error naming the first sample that is NaN or Inf.
void require_finite(const Array& in);

/// Convolves `plane` along `axis` with the odd-length `kernel`, reflect-101 borders.
Plane convolve_axis(const Plane& plane, const std::vector<std::size_t>& shape, std::size_t axis,
                    const std::vector<float>& kernel);

/// Normalised sampled Gaussian of odd size `size` and `sigma` (sigma 0 = identity).
std::vector<float> gaussian_kernel(int size, double sigma);

/// Separable Gaussian smoothing along every axis longer than 1.
Plane gaussian_smooth(const Plane& plane, const std::vector<std::size_t>& shape, int size,
                      double sigma);

/// Robust noise sigma of one plane: the separable second difference [1 -2 1]
/// along every axis (for images this is Immerkaer's 1996 mask) cancels
/// linear structure; sigma = 1.4826 * median|r| / sqrt(6^dims). The median
/// makes it insensitive to impulses and sparse edges. Planes with more than
/// 2^14 samples are evaluated on a fixed stride.
double plane_noise_sigma(const Plane& plane, const std::vector<std::size_t>& shape);

}  // namespace aploop::epf::detail
