// Highway runtime dispatch: this file is compiled once per target instruction
// set (foreach_target.h re-includes it) and HWY_DYNAMIC_DISPATCH picks the best
// one the CPU supports at run time.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
// Must come after foreach_target.h.
#include <hwy/aligned_allocator.h>
#include <hwy/highway.h>
#include <hwy/targets.h>

#include <algorithm>
#include <cstring>

#include "kernels.hpp"

HWY_BEFORE_NAMESPACE();
namespace aploop::epf::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::ScalableTag<float>;

// Scratch rows for per-channel vectors: Highway vectors may be sizeless (SVE),
// so they cannot live in arrays; channel loops keep them in aligned memory.
constexpr std::size_t kMaxLanesF = HWY_MAX_BYTES / sizeof(float);

template <class V>
void store_valid(DF d, V v, float* dst, std::size_t count) {
  if (count == hn::Lanes(d)) {
    hn::StoreU(v, d, dst);
  } else {
    HWY_ALIGN float tmp[kMaxLanesF];
    hn::Store(v, d, tmp);
    std::memcpy(dst, tmp, count * sizeof(float));
  }
}

#if !HWY_HAVE_SCALABLE
// Fixed channel counts (1-4, nearly all images) keep every per-channel value
// in registers, and the long sums use several accumulators so the loops are
// bound by throughput, not by the latency of one addition chain. Scalable
// targets (SVE, RVV) cannot hold vectors in arrays and use the generic code.
template <int kC>
void WindowStatsFixed(const Grid& g, const Planes& p, std::size_t q, std::size_t j0,
                      std::size_t j1) {
  using V = hn::Vec<DF>;
  const DF d;
  const std::size_t lanes = hn::Lanes(d);
  const std::size_t sb = g.s_base(q);
  const std::size_t mb = g.md_base(q);
  const std::size_t n = g.window_size;
  const std::ptrdiff_t* off = g.offset.data();
  const auto inv_n = hn::Set(d, 1.0f / static_cast<float>(n));
  const float* s[kC];
  for (int c = 0; c < kC; ++c) s[c] = p.s[c] + sb;
  for (std::size_t j = j0; j < j1; j += lanes) {
    const std::size_t count = std::min(lanes, j1 - j);
    V mean[kC];
    for (int c = 0; c < kC; ++c) mean[c] = hn::LoadU(d, p.m[c] + mb + j);
    V d0 = hn::Zero(d), d1 = hn::Zero(d);
    std::size_t o = 0;
    auto distance = [&](std::size_t oo) {
      V ss = hn::Zero(d);
      for (int c = 0; c < kC; ++c) {
        const V diff = hn::Sub(hn::LoadU(d, s[c] + j + off[oo]), mean[c]);
        ss = hn::MulAdd(diff, diff, ss);
      }
      return hn::Sqrt(ss);
    };
    for (; o + 2 <= n; o += 2) {
      d0 = hn::Add(d0, distance(o));
      d1 = hn::Add(d1, distance(o + 1));
    }
    for (; o < n; ++o) d0 = hn::Add(d0, distance(o));
    store_valid(d, hn::Mul(hn::Add(d0, d1), inv_n), p.d + mb + j, count);
  }
}

// One accumulation kernel for both modes; Improved selects the weights.
template <int kC, bool kImproved>
void GatherFixed(const Grid& g, const Planes& p, const float* const* init, float* const* out,
                 float tau, bool noise_only, bool soft, float self_weight, std::size_t q,
                 std::size_t j0, std::size_t j1) {
  using V = hn::Vec<DF>;
  const DF d;
  const std::size_t lanes = hn::Lanes(d);
  const std::size_t sb = g.s_base(q);
  const std::size_t mb = g.md_base(q);
  const std::size_t rb = q * g.line;
  const std::size_t n = g.window_size;
  const std::ptrdiff_t* off = g.offset.data();
  const std::uint8_t* border = g.border.data();
  const V vtau = hn::Set(d, tau);
  const V inv_tau = hn::Set(d, tau > 0 ? 1.0f / tau : 0.0f);
  const V one = hn::Set(d, 1.0f);
  const V zero = hn::Zero(d);
  const float* m[kC];
  for (int c = 0; c < kC; ++c) m[c] = p.m[c] + mb;
  const float* dm_plane = p.d + mb;
  for (std::size_t j = j0; j < j1; j += lanes) {
    const std::size_t count = std::min(lanes, j1 - j);
    V sample[kC];
    V theta[kC];
    for (int c = 0; c < kC; ++c) {
      sample[c] = hn::LoadU(d, p.s[c] + sb + j);
      HWY_ALIGN float first[kMaxLanesF] = {};
      std::memcpy(first, init[c] + rb + j, count * sizeof(float));
      // Reference: Theta starts at the raw value, Omega at 1.
      theta[c] =
          kImproved ? hn::Mul(hn::Set(d, self_weight), hn::Load(d, first)) : hn::Load(d, first);
    }
    V omega = kImproved ? hn::Set(d, self_weight) : one;
    for (std::size_t o = 0; o < n; ++o) {
      if (!kImproved && noise_only && border[o]) continue;
      // The window that has this sample at offset o is centred at x = p - o.
      const std::ptrdiff_t x = static_cast<std::ptrdiff_t>(j) - off[o];
      const V dm = hn::LoadU(d, dm_plane + x);
      const auto edge = hn::Gt(dm, vtau);
      if (hn::AllTrue(d, edge)) continue;
      V mean[kC];
      V ss = zero;
      for (int c = 0; c < kC; ++c) {
        mean[c] = hn::LoadU(d, m[c] + x);
        const V diff = hn::Sub(sample[c], mean[c]);
        ss = hn::MulAdd(diff, diff, ss);
      }
      const V delta = hn::Sqrt(ss);
      V w;
      if constexpr (kImproved) {
        V gw = hn::IfThenZeroElse(edge, one);
        if (soft) {
          const V r = hn::Mul(dm, inv_tau);
          const V u = hn::Max(hn::NegMulAdd(r, r, one), zero);  // (1 - r^2)_+
          gw = hn::IfThenZeroElse(edge, hn::Mul(u, u));
        }
        const V t = hn::Max(hn::Sub(vtau, delta), zero);
        w = hn::Mul(hn::Mul(t, t), gw);
      } else {
        const auto noise = hn::Gt(delta, vtau);
        auto update = hn::Not(edge);
        if (noise_only) update = hn::And(update, noise);
        if (border[o]) update = hn::AndNot(noise, update);  // window-border rule
        const V t = hn::Sub(vtau, delta);
        w = hn::IfThenElseZero(update, hn::Mul(t, t));
      }
      omega = hn::Add(omega, w);
      for (int c = 0; c < kC; ++c) theta[c] = hn::MulAdd(w, mean[c], theta[c]);
    }
    for (int c = 0; c < kC; ++c) store_valid(d, hn::Div(theta[c], omega), out[c] + rb + j, count);
  }
}
#endif  // !HWY_HAVE_SCALABLE

void WindowStats(const Grid& g, const Planes& p, std::size_t q, std::size_t j0, std::size_t j1) {
#if !HWY_HAVE_SCALABLE
  switch (p.channels) {
    case 1:
      return WindowStatsFixed<1>(g, p, q, j0, j1);
    case 2:
      return WindowStatsFixed<2>(g, p, q, j0, j1);
    case 3:
      return WindowStatsFixed<3>(g, p, q, j0, j1);
    case 4:
      return WindowStatsFixed<4>(g, p, q, j0, j1);
    default:
      break;
  }
#endif
  const DF d;
  const std::size_t lanes = hn::Lanes(d);
  const int C = p.channels;
  const std::size_t sb = g.s_base(q);
  const std::size_t mb = g.md_base(q);
  const std::size_t n = g.window_size;
  const std::ptrdiff_t* off = g.offset.data();
  const auto inv_n = hn::Set(d, 1.0f / static_cast<float>(n));
  HWY_ALIGN float mean[kMaxChannels * kMaxLanesF];
  for (std::size_t j = j0; j < j1; j += lanes) {
    const std::size_t count = std::min(lanes, j1 - j);
    for (int c = 0; c < C; ++c) hn::Store(hn::LoadU(d, p.m[c] + mb + j), d, mean + c * lanes);
    auto dsum = hn::Zero(d);
    for (std::size_t o = 0; o < n; ++o) {
      auto ss = hn::Zero(d);
      for (int c = 0; c < C; ++c) {
        const auto diff =
            hn::Sub(hn::LoadU(d, p.s[c] + sb + j + off[o]), hn::Load(d, mean + c * lanes));
        ss = hn::MulAdd(diff, diff, ss);
      }
      dsum = hn::Add(dsum, hn::Sqrt(ss));
    }
    for (int c = 0; c < C; ++c)
      store_valid(d, hn::Load(d, mean + c * lanes), p.m[c] + mb + j, count);
    store_valid(d, hn::Mul(dsum, inv_n), p.d + mb + j, count);
  }
}

// Any channel count (and scalable targets): per-channel vectors live in
// aligned scratch memory; the weights are those of GatherFixed.
template <bool kImproved>
void GatherGeneric(const Grid& g, const Planes& p, const float* const* init, float* const* out,
                   float tau, bool noise_only, bool soft, float self_weight, std::size_t q,
                   std::size_t j0, std::size_t j1) {
  const DF d;
  const std::size_t lanes = hn::Lanes(d);
  const int C = p.channels;
  const std::size_t sb = g.s_base(q);
  const std::size_t mb = g.md_base(q);
  const std::size_t rb = q * g.line;
  const std::size_t n = g.window_size;
  const std::ptrdiff_t* off = g.offset.data();
  const std::uint8_t* border = g.border.data();
  const auto vtau = hn::Set(d, tau);
  const auto inv_tau = hn::Set(d, tau > 0 ? 1.0f / tau : 0.0f);
  const auto one = hn::Set(d, 1.0f);
  const auto zero = hn::Zero(d);
  const auto start_weight = hn::Set(d, kImproved ? self_weight : 1.0f);
  HWY_ALIGN float sample[kMaxChannels * kMaxLanesF];
  HWY_ALIGN float theta[kMaxChannels * kMaxLanesF];
  for (std::size_t j = j0; j < j1; j += lanes) {
    const std::size_t count = std::min(lanes, j1 - j);
    for (int c = 0; c < C; ++c) {
      hn::Store(hn::LoadU(d, p.s[c] + sb + j), d, sample + c * lanes);
      // Reference: Theta starts at the raw value, Omega at 1; improved: the
      // self weight on the cleaned value.
      HWY_ALIGN float first[kMaxLanesF] = {};
      std::memcpy(first, init[c] + rb + j, count * sizeof(float));
      hn::Store(hn::Mul(start_weight, hn::Load(d, first)), d, theta + c * lanes);
    }
    auto omega = start_weight;
    for (std::size_t o = 0; o < n; ++o) {
      if (!kImproved && noise_only && border[o]) continue;
      // The window that has this sample at offset o is centred at x = p - o.
      const std::size_t xm = mb + j - off[o];
      const auto dm = hn::LoadU(d, p.d + xm);
      const auto edge = hn::Gt(dm, vtau);
      if (hn::AllTrue(d, edge)) continue;
      auto ss = hn::Zero(d);
      for (int c = 0; c < C; ++c) {
        const auto diff = hn::Sub(hn::Load(d, sample + c * lanes), hn::LoadU(d, p.m[c] + xm));
        ss = hn::MulAdd(diff, diff, ss);
      }
      const auto delta = hn::Sqrt(ss);
      auto w = zero;
      if constexpr (kImproved) {
        auto gw = hn::IfThenZeroElse(edge, one);
        if (soft) {
          const auto r = hn::Mul(dm, inv_tau);
          const auto u = hn::Max(hn::NegMulAdd(r, r, one), zero);  // (1 - r^2)_+
          gw = hn::IfThenZeroElse(edge, hn::Mul(u, u));
        }
        const auto t = hn::Max(hn::Sub(vtau, delta), zero);
        w = hn::Mul(hn::Mul(t, t), gw);
      } else {
        const auto noise = hn::Gt(delta, vtau);
        auto update = hn::Not(edge);
        if (noise_only) update = hn::And(update, noise);
        if (border[o]) update = hn::AndNot(noise, update);  // window-border rule
        const auto t = hn::Sub(vtau, delta);
        w = hn::IfThenElseZero(update, hn::Mul(t, t));
      }
      omega = hn::Add(omega, w);
      for (int c = 0; c < C; ++c) {
        float* th = theta + c * lanes;
        hn::Store(hn::MulAdd(w, hn::LoadU(d, p.m[c] + xm), hn::Load(d, th)), d, th);
      }
    }
    for (int c = 0; c < C; ++c) {
      store_valid(d, hn::Div(hn::Load(d, theta + c * lanes), omega), out[c] + rb + j, count);
    }
  }
}

void GatherReference(const Grid& g, const Planes& p, const float* const* raw, float* const* out,
                     float tau, bool noise_only, std::size_t q, std::size_t j0, std::size_t j1) {
#if !HWY_HAVE_SCALABLE
  switch (p.channels) {
    case 1:
      return GatherFixed<1, false>(g, p, raw, out, tau, noise_only, false, 0, q, j0, j1);
    case 2:
      return GatherFixed<2, false>(g, p, raw, out, tau, noise_only, false, 0, q, j0, j1);
    case 3:
      return GatherFixed<3, false>(g, p, raw, out, tau, noise_only, false, 0, q, j0, j1);
    case 4:
      return GatherFixed<4, false>(g, p, raw, out, tau, noise_only, false, 0, q, j0, j1);
    default:
      break;
  }
#endif
  GatherGeneric<false>(g, p, raw, out, tau, noise_only, false, 0, q, j0, j1);
}

void GatherImproved(const Grid& g, const Planes& p, const float* const* self, float* const* out,
                    float tau, bool soft, float self_weight, std::size_t q, std::size_t j0,
                    std::size_t j1) {
#if !HWY_HAVE_SCALABLE
  switch (p.channels) {
    case 1:
      return GatherFixed<1, true>(g, p, self, out, tau, false, soft, self_weight, q, j0, j1);
    case 2:
      return GatherFixed<2, true>(g, p, self, out, tau, false, soft, self_weight, q, j0, j1);
    case 3:
      return GatherFixed<3, true>(g, p, self, out, tau, false, soft, self_weight, q, j0, j1);
    case 4:
      return GatherFixed<4, true>(g, p, self, out, tau, false, soft, self_weight, q, j0, j1);
    default:
      break;
  }
#endif
  GatherGeneric<true>(g, p, self, out, tau, false, soft, self_weight, q, j0, j1);
}

// Median of 9 (Devillard's opt_med9 network, 19 compare-exchanges) and of 5
// (7), in registers; other box sizes use the generic transposition sort.
template <class V>
HWY_INLINE void Sort2(V& a, V& b) {
  const V lo = hn::Min(a, b);
  b = hn::Max(a, b);
  a = lo;
}

void BoxMedianSmall(const Grid& g, const float* padded, float* out, std::size_t q, std::size_t j0,
                    std::size_t j1) {
  const DF d;
  const std::size_t lanes = hn::Lanes(d);
  const std::size_t sb = g.s_base(q);
  const std::size_t rb = q * g.line;
  const std::ptrdiff_t* off = g.offset.data();
  const float* base = padded + sb;
  for (std::size_t j = j0; j < j1; j += lanes) {
    const std::size_t count = std::min(lanes, j1 - j);
    const float* b = base + j;
    if (g.window_size == 9) {
      auto p0 = hn::LoadU(d, b + off[0]), p1 = hn::LoadU(d, b + off[1]),
           p2 = hn::LoadU(d, b + off[2]);
      auto p3 = hn::LoadU(d, b + off[3]), p4 = hn::LoadU(d, b + off[4]),
           p5 = hn::LoadU(d, b + off[5]);
      auto p6 = hn::LoadU(d, b + off[6]), p7 = hn::LoadU(d, b + off[7]),
           p8 = hn::LoadU(d, b + off[8]);
      Sort2(p1, p2);
      Sort2(p4, p5);
      Sort2(p7, p8);
      Sort2(p0, p1);
      Sort2(p3, p4);
      Sort2(p6, p7);
      Sort2(p1, p2);
      Sort2(p4, p5);
      Sort2(p7, p8);
      Sort2(p0, p3);
      Sort2(p5, p8);
      Sort2(p4, p7);
      Sort2(p3, p6);
      Sort2(p1, p4);
      Sort2(p2, p5);
      Sort2(p4, p7);
      Sort2(p4, p2);
      Sort2(p6, p4);
      Sort2(p4, p2);
      store_valid(d, p4, out + rb + j, count);
    } else {  // 5
      auto p0 = hn::LoadU(d, b + off[0]), p1 = hn::LoadU(d, b + off[1]),
           p2 = hn::LoadU(d, b + off[2]);
      auto p3 = hn::LoadU(d, b + off[3]), p4 = hn::LoadU(d, b + off[4]);
      Sort2(p0, p1);
      Sort2(p3, p4);
      Sort2(p0, p3);
      Sort2(p1, p4);
      Sort2(p1, p2);
      Sort2(p2, p3);
      Sort2(p1, p2);
      store_valid(d, p2, out + rb + j, count);
    }
  }
}

void BoxMedian(const Grid& g, const float* padded, float* out, std::size_t q, std::size_t j0,
               std::size_t j1) {
  if (g.window_size == 9 || g.window_size == 5) return BoxMedianSmall(g, padded, out, q, j0, j1);
  const DF d;
  const std::size_t lanes = hn::Lanes(d);
  const std::size_t sb = g.s_base(q);
  const std::size_t rb = q * g.line;
  const std::size_t n = g.window_size;
  const std::ptrdiff_t* off = g.offset.data();
  // Odd-even transposition sort of n vectors: n rounds of compare-exchange on
  // neighbours sort every lane; the middle element is each lane's median.
  hwy::AlignedFreeUniquePtr<float[]> v = hwy::AllocateAligned<float>(n * lanes);
  for (std::size_t j = j0; j < j1; j += lanes) {
    const std::size_t count = std::min(lanes, j1 - j);
    for (std::size_t o = 0; o < n; ++o)
      hn::Store(hn::LoadU(d, padded + sb + j + off[o]), d, &v[o * lanes]);
    for (std::size_t round = 0; round < n; ++round) {
      for (std::size_t i = round & 1; i + 1 < n; i += 2) {
        const auto a = hn::Load(d, &v[i * lanes]);
        const auto b = hn::Load(d, &v[(i + 1) * lanes]);
        hn::Store(hn::Min(a, b), d, &v[i * lanes]);
        hn::Store(hn::Max(a, b), d, &v[(i + 1) * lanes]);
      }
    }
    store_valid(d, hn::Load(d, &v[(n / 2) * lanes]), out + rb + j, count);
  }
}

void MinMax(const float* data, std::size_t n, float* lo, float* hi) {
  const DF d;
  const std::size_t lanes = hn::Lanes(d);
  auto vlo = hn::Set(d, data[0]);
  auto vhi = vlo;
  std::size_t i = 0;
  for (; i + lanes <= n; i += lanes) {
    const auto v = hn::LoadU(d, data + i);
    vlo = hn::Min(vlo, v);
    vhi = hn::Max(vhi, v);
  }
  float l = hn::GetLane(hn::MinOfLanes(d, vlo));
  float h = hn::GetLane(hn::MaxOfLanes(d, vhi));
  for (; i < n; ++i) {
    l = std::min(l, data[i]);
    h = std::max(h, data[i]);
  }
  *lo = l;
  *hi = h;
}

void Deinterleave(const float* in, std::size_t n, int channels, float* const* planes) {
  const DF d;
  const std::size_t lanes = hn::Lanes(d);
  std::size_t i = 0;
  if (channels == 3) {
    for (; i + lanes <= n; i += lanes) {
      hn::Vec<DF> a, b, c;
      hn::LoadInterleaved3(d, in + 3 * i, a, b, c);
      hn::StoreU(a, d, planes[0] + i);
      hn::StoreU(b, d, planes[1] + i);
      hn::StoreU(c, d, planes[2] + i);
    }
  } else if (channels == 1) {
    std::memcpy(planes[0], in, n * sizeof(float));
    return;
  }
  const auto C = static_cast<std::size_t>(channels);
  for (; i < n; ++i) {
    for (std::size_t c = 0; c < C; ++c) planes[c][i] = in[i * C + c];
  }
}

void Interleave(const float* const* planes, std::size_t n, int channels, float* out) {
  const DF d;
  const std::size_t lanes = hn::Lanes(d);
  std::size_t i = 0;
  if (channels == 3) {
    for (; i + lanes <= n; i += lanes) {
      hn::StoreInterleaved3(hn::LoadU(d, planes[0] + i), hn::LoadU(d, planes[1] + i),
                            hn::LoadU(d, planes[2] + i), d, out + 3 * i);
    }
  } else if (channels == 1) {
    std::memcpy(out, planes[0], n * sizeof(float));
    return;
  }
  const auto C = static_cast<std::size_t>(channels);
  for (; i < n; ++i) {
    for (std::size_t c = 0; c < C; ++c) out[i * C + c] = planes[c][i];
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace aploop::epf::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace aploop::epf::detail {

HWY_EXPORT(WindowStats);
HWY_EXPORT(GatherReference);
HWY_EXPORT(GatherImproved);
HWY_EXPORT(BoxMedian);
HWY_EXPORT(MinMax);
HWY_EXPORT(Deinterleave);
HWY_EXPORT(Interleave);

void min_max(const float* data, std::size_t n, float* lo, float* hi) {
  HWY_DYNAMIC_DISPATCH(MinMax)(data, n, lo, hi);
}
void deinterleave(const float* in, std::size_t n, int channels, float* const* planes) {
  HWY_DYNAMIC_DISPATCH(Deinterleave)(in, n, channels, planes);
}
void interleave(const float* const* planes, std::size_t n, int channels, float* out) {
  HWY_DYNAMIC_DISPATCH(Interleave)(planes, n, channels, out);
}

void window_stats(const Grid& g, const Planes& p, std::size_t q, std::size_t j0, std::size_t j1) {
  HWY_DYNAMIC_DISPATCH(WindowStats)(g, p, q, j0, j1);
}
void gather_reference(const Grid& g, const Planes& p, const float* const* raw, float* const* out,
                      float tau, bool noise_only, std::size_t q, std::size_t j0, std::size_t j1) {
  HWY_DYNAMIC_DISPATCH(GatherReference)(g, p, raw, out, tau, noise_only, q, j0, j1);
}
void gather_improved(const Grid& g, const Planes& p, const float* const* self, float* const* out,
                     float tau, bool soft, float self_weight, std::size_t q, std::size_t j0,
                     std::size_t j1) {
  HWY_DYNAMIC_DISPATCH(GatherImproved)(g, p, self, out, tau, soft, self_weight, q, j0, j1);
}
void box_median(const Grid& g, const float* padded, float* out, std::size_t q, std::size_t j0,
                std::size_t j1) {
  HWY_DYNAMIC_DISPATCH(BoxMedian)(g, padded, out, q, j0, j1);
}

// HWY_TARGETS here is the set this file was compiled for (foreach_target.h).
std::vector<std::int64_t> available_targets() { return hwy::SupportedAndGeneratedTargets(); }

std::int64_t dispatched_target() {
  // Lower bits are better targets; the dispatch takes the best one supported.
  const std::int64_t targets = hwy::SupportedTargets() & HWY_TARGETS;
  return targets & -targets;
}

const char* target_name(std::int64_t target) { return hwy::TargetName(target); }

void force_target_for_test(std::int64_t target) { hwy::SetSupportedTargetsForTest(target); }

}  // namespace aploop::epf::detail
#endif
