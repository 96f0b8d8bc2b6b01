#pragma once
// Internal layout of the EPF core. Every channel is kept as its own padded
// plane (structure of arrays) so the kernels can vectorise along the last
// axis: the window sample x+o of consecutive centres x is contiguous.
//
// Window of size k on an axis: offsets -lo..hi with lo = k/2, hi = k-1-lo
// (for even k the window reaches one sample further back than forward).
// Padded planes have extent n + k - 1 on every axis plus kTail floats at the
// end of each last-axis line, so vector loads may run past the data.
//  - S planes (window samples): data index i sits at i + lo, the margin holds
//    the mirrored data (reflect-101: ... c b | a b c ... | b a ...).
//  - M/D planes (per-window mean and mean distance): data index i sits at
//    i + hi; the margin holds "no window" (D = +inf, M = 0), which the gather
//    pass reads for windows that would be centred outside the data.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace aploop::epf::detail {

inline constexpr std::size_t kTail = 64;

/// Reflect-101 index into [0, n): ..., 2, 1, 0, 1, 2, ..., n-2, n-1, n-2, ...
inline std::ptrdiff_t mirror(std::ptrdiff_t i, std::ptrdiff_t n) {
  // Fast paths without a division: inside, or one reflection away.
  if (i >= 0 && i < n) return i;
  if (n == 1) return 0;
  if (i < 0 && -i < n) return -i;
  if (i >= n && i < 2 * n - 1) return 2 * (n - 1) - i;
  const std::ptrdiff_t period = 2 * (n - 1);
  i %= period;
  if (i < 0) i += period;
  return i < n ? i : period - i;
}

struct Grid {
  std::vector<std::size_t> shape;      ///< data extent per axis
  std::vector<int> k, lo, hi;          ///< window size and reach per axis
  std::vector<std::size_t> pext;       ///< padded extent per axis (last axis includes kTail)
  std::vector<std::size_t> stride;     ///< padded strides (last axis stride 1)
  std::size_t plane = 0;               ///< floats per padded plane
  std::size_t outer = 1;               ///< number of last-axis lines in the data
  std::size_t line = 0;                ///< data extent of the last axis
  std::size_t window_size = 1;         ///< N = prod k
  std::vector<std::ptrdiff_t> offset;  ///< flat offset of each window sample o (S planes)
  std::vector<std::uint8_t> border;    ///< whether window sample o is on the window border

  Grid(const std::vector<std::size_t>& shape, const std::vector<int>& window);

  /// Padded flat index of data position (line q, 0) shifted by `shift[d]` per axis.
  [[nodiscard]] std::size_t line_base(std::size_t q, const std::vector<int>& shift) const;
  [[nodiscard]] std::size_t s_base(std::size_t q) const { return line_base(q, lo); }
  [[nodiscard]] std::size_t md_base(std::size_t q) const { return line_base(q, hi); }

  /// Window means of an S plane, written into an M plane (the M/D layout):
  /// separable sums of k samples per axis, k·dims additions per sample
  /// instead of prod(k).
  void window_means(const float* s_padded, float* m_padded) const;

  /// Copies one unpadded channel plane (data layout, last axis fastest) into
  /// an S plane with mirrored margins.
  void fill_mirrored(const float* data, float* padded) const;
};

}  // namespace aploop::epf::detail
