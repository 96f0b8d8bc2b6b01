#include "grid.hpp"

#include <algorithm>

#include "recycling_allocator.hpp"

namespace aploop::epf::detail {

Grid::Grid(const std::vector<std::size_t>& shape_, const std::vector<int>& window)
    : shape(shape_), k(window) {
  const std::size_t dims = shape.size();
  lo.resize(dims);
  hi.resize(dims);
  pext.resize(dims);
  stride.resize(dims);
  for (std::size_t d = 0; d < dims; ++d) {
    lo[d] = k[d] / 2;
    hi[d] = k[d] - 1 - lo[d];
    pext[d] = shape[d] + static_cast<std::size_t>(k[d]) - 1 + (d + 1 == dims ? kTail : 0);
    window_size *= static_cast<std::size_t>(k[d]);
  }
  stride[dims - 1] = 1;
  for (std::size_t d = dims - 1; d-- > 0;) stride[d] = stride[d + 1] * pext[d + 1];
  plane = stride[0] * pext[0];
  line = shape[dims - 1];
  for (std::size_t d = 0; d + 1 < dims; ++d) outer *= shape[d];

  // Window sample offsets in row-major order of the window, outermost first.
  std::vector<int> o(dims);
  for (std::size_t d = 0; d < dims; ++d) o[d] = -lo[d];
  for (std::size_t n = 0; n < window_size; ++n) {
    std::ptrdiff_t off = 0;
    bool on_border = false;
    for (std::size_t d = 0; d < dims; ++d) {
      off += static_cast<std::ptrdiff_t>(o[d]) * static_cast<std::ptrdiff_t>(stride[d]);
      // An axis of window size 1 has no border (its only sample is the centre line).
      if (k[d] > 1 && (o[d] == -lo[d] || o[d] == hi[d])) on_border = true;
    }
    offset.push_back(off);
    border.push_back(on_border ? 1 : 0);
    for (std::size_t d = dims; d-- > 0;) {
      if (++o[d] <= hi[d]) break;
      o[d] = -lo[d];
    }
  }
}

std::size_t Grid::line_base(std::size_t q, const std::vector<int>& shift) const {
  const std::size_t dims = shape.size();
  auto base = static_cast<std::size_t>(shift[dims - 1]);
  for (std::size_t d = dims - 1; d-- > 0;) {
    const std::size_t i = q % shape[d];
    q /= shape[d];
    base += (i + static_cast<std::size_t>(shift[d])) * stride[d];
  }
  return base;
}

void Grid::fill_mirrored(const float* data, float* padded) const {
  const std::size_t dims = shape.size();
  // Data strides (unpadded).
  std::vector<std::size_t> dstride(dims, 1);
  for (std::size_t d = dims - 1; d-- > 0;) dstride[d] = dstride[d + 1] * shape[d + 1];
  // Walk all padded lines (outer axes), mirror each outer index, then the last axis.
  std::size_t lines = 1;
  for (std::size_t d = 0; d + 1 < dims; ++d) lines *= pext[d];
  const auto n_last = static_cast<std::ptrdiff_t>(line);
  const std::size_t last_ext = line + static_cast<std::size_t>(k[dims - 1]) - 1;
  for (std::size_t l = 0; l < lines; ++l) {
    std::size_t rem = l;
    std::size_t src = 0;
    std::size_t dst = 0;
    for (std::size_t d = dims - 1; d-- > 0;) {
      const std::size_t pi = rem % pext[d];
      rem /= pext[d];
      const auto i =
          mirror(static_cast<std::ptrdiff_t>(pi) - lo[d], static_cast<std::ptrdiff_t>(shape[d]));
      src += static_cast<std::size_t>(i) * dstride[d];
      dst += pi * stride[d];
    }
    float* out = padded + dst;
    const float* in = data + src;
    const auto l0 = static_cast<std::ptrdiff_t>(lo[dims - 1]);
    std::copy(in, in + n_last, out + l0);  // the line itself, then its mirrored margins
    for (std::ptrdiff_t j = 0; j < l0; ++j) out[j] = in[mirror(j - l0, n_last)];
    for (auto j = static_cast<std::ptrdiff_t>(l0 + n_last);
         j < static_cast<std::ptrdiff_t>(last_ext); ++j) {
      out[j] = in[mirror(j - l0, n_last)];
    }
    std::fill(out + last_ext, out + pext[dims - 1], 0.0f);
  }
}

void Grid::window_means(const float* s_padded, float* m_padded) const {
  const std::size_t dims = shape.size();
  std::vector<float, RecyclingAllocator<float>> t(s_padded, s_padded + plane);
  // Last axis: each padded line, sums of k consecutive samples.
  {
    const std::size_t lines = plane / pext[dims - 1];
    const auto k_last = static_cast<std::size_t>(k[dims - 1]);
    std::vector<float> buf(pext[dims - 1]);
    for (std::size_t l = 0; l < lines; ++l) {
      float* row = t.data() + l * pext[dims - 1];
      std::copy(row, row + pext[dims - 1], buf.begin());
      std::fill(row, row + line, 0.0f);
      for (std::size_t o = 0; o < k_last; ++o) {
        const float* src = buf.data() + o;
        for (std::size_t j = 0; j < line; ++j) row[j] += src[j];  // contiguous: vectorises
      }
    }
  }
  // Outer axes, innermost first: block i (all of the faster axes) becomes
  // the sum of blocks i .. i+k-1, in place in ascending order.
  for (std::size_t a = dims - 1; a-- > 0;) {
    std::size_t outer_blocks = 1;
    for (std::size_t d = 0; d < a; ++d) outer_blocks *= pext[d];
    const std::size_t block = stride[a];
    const auto ka = static_cast<std::size_t>(k[a]);
    for (std::size_t ob = 0; ob < outer_blocks; ++ob) {
      float* base = t.data() + ob * pext[a] * block;
      for (std::size_t i = 0; i < shape[a]; ++i) {
        float* dst = base + i * block;
        for (std::size_t o = 1; o < ka; ++o) {
          const float* src = base + (i + o) * block;
          for (std::size_t x = 0; x < block; ++x) dst[x] += src[x];
        }
      }
    }
  }
  const float inv_n = 1.0f / static_cast<float>(window_size);
  const std::vector<int> no_shift(dims, 0);
  for (std::size_t q = 0; q < outer; ++q) {
    const float* src = t.data() + line_base(q, no_shift);
    float* dst = m_padded + md_base(q);
    for (std::size_t j = 0; j < line; ++j) dst[j] = src[j] * inv_n;
  }
}

}  // namespace aploop::epf::detail
