#pragma once
// SIMD kernels of the EPF core (Google Highway, runtime dispatch to the best
// instruction set of the machine: AVX-512/AVX2/SSE4 on x86, NEON/SVE on ARM).
// Each kernel processes one block [j0, j1) of one last-axis line q, so the
// caller can spread blocks over threads; every output sample is written by
// exactly one block, which keeps results independent of the thread count.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "grid.hpp"

namespace aploop::epf::detail {

/// Largest channel count the kernels take (channels are looped at run time).
inline constexpr int kMaxChannels = 16;

struct Planes {
  const float* const* s;  ///< C padded S planes (window samples)
  float* const* m;        ///< C padded M planes (window means, output of window_stats)
  float* d;               ///< padded D plane (mean distance delta_m)
  int channels;
};

/// Mean distance for centres of block (q, [j0, j1)), given the window means
/// M_c (Grid::window_means): D(x) = mean over the window of
/// ||S(x+o) - M(x)||_2 (epf.md step 3).
void window_stats(const Grid& g, const Planes& p, std::size_t q, std::size_t j0, std::size_t j1);

/// Reference accumulation (epf.md steps 4-5) for samples of block (q, [j0, j1)):
/// Theta starts at the raw value, Omega at 1; every non-edge window x that
/// contains the sample adds w = (tau - delta)^2 times its mean, subject to the
/// class rule and the window-border rule. `raw` and `out` are unpadded planes.
void gather_reference(const Grid& g, const Planes& p, const float* const* raw, float* const* out,
                      float tau, bool noise_only, std::size_t q, std::size_t j0, std::size_t j1);

/// Improved accumulation (docs/epf.md): window weight
/// g = (1 - (delta_m/tau)^2)_+^2 (soft) or [delta_m <= tau] (hard), sample
/// weight (tau - delta)_+^2, self weight `self_weight` on `self`.
void gather_improved(const Grid& g, const Planes& p, const float* const* self, float* const* out,
                     float tau, bool soft, float self_weight, std::size_t q, std::size_t j0,
                     std::size_t j1);

/// Per-sample median over a box of size `box` per axis around each sample of
/// block (q, [j0, j1)), read from a padded plane whose margins (at least
/// box/2 on each side) are mirrored. Writes an unpadded plane.
void box_median(const Grid& g, const float* padded, float* out, std::size_t q, std::size_t j0,
                std::size_t j1);

/// Smallest and largest of n >= 1 values.
void min_max(const float* data, std::size_t n, float* lo, float* hi);
/// n interleaved samples of `channels` values <-> one plane per channel.
void deinterleave(const float* in, std::size_t n, int channels, float* const* planes);
void interleave(const float* const* planes, std::size_t n, int channels, float* out);

/// Highway targets (instruction sets, as HWY_AVX2 etc.) the kernels were
/// compiled for and this CPU runs, best first.
std::vector<std::int64_t> available_targets();
/// The target HWY_DYNAMIC_DISPATCH runs the kernels on now.
std::int64_t dispatched_target();
/// "AVX2", "SSE4", "EMU128", ...
const char* target_name(std::int64_t target);
/// Tests only: run the kernels on `target` (one of available_targets()) from
/// now on; 0 returns to the best one.
void force_target_for_test(std::int64_t target);

}  // namespace aploop::epf::detail
