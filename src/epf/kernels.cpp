// Highway runtime dispatch: this file is compiled once per target instruction
// set (foreach_target.h re-includes it) and HWY_DYNAMIC_DISPATCH picks the best
// one the CPU supports at run time.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
// Must come after foreach_target.h.
#include <hwy/aligned_allocator.h>
#include <hwy/highway.h>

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

void WindowStats(const Grid& g, const Planes& p, std::size_t q, std::size_t j0, std::size_t j1) {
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
    for (int c = 0; c < C; ++c) {
      const float* s = p.s[c] + sb + j;
      auto acc = hn::Zero(d);
      for (std::size_t o = 0; o < n; ++o) acc = hn::Add(acc, hn::LoadU(d, s + off[o]));
      hn::Store(hn::Mul(acc, inv_n), d, mean + c * lanes);
    }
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

void GatherReference(const Grid& g, const Planes& p, const float* const* raw, float* const* out,
                     float tau, bool noise_only, std::size_t q, std::size_t j0, std::size_t j1) {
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
  HWY_ALIGN float sample[kMaxChannels * kMaxLanesF];
  HWY_ALIGN float theta[kMaxChannels * kMaxLanesF];
  for (std::size_t j = j0; j < j1; j += lanes) {
    const std::size_t count = std::min(lanes, j1 - j);
    for (int c = 0; c < C; ++c) {
      hn::Store(hn::LoadU(d, p.s[c] + sb + j), d, sample + c * lanes);
      // Theta starts at the sample's own (unsmoothed) value, Omega at 1.
      HWY_ALIGN float init[kMaxLanesF] = {};
      std::memcpy(init, raw[c] + rb + j, count * sizeof(float));
      hn::Store(hn::Load(d, init), d, theta + c * lanes);
    }
    auto omega = hn::Set(d, 1.0f);
    for (std::size_t o = 0; o < n; ++o) {
      if (noise_only && border[o]) continue;  // border samples may only be updated as "neither"
      // The window that has this sample at offset o is centred at x = p - o.
      const std::size_t xm = mb + j - off[o];
      const auto edge = hn::Gt(hn::LoadU(d, p.d + xm), vtau);
      if (hn::AllTrue(d, edge)) continue;
      auto ss = hn::Zero(d);
      for (int c = 0; c < C; ++c) {
        const auto diff = hn::Sub(hn::Load(d, sample + c * lanes), hn::LoadU(d, p.m[c] + xm));
        ss = hn::MulAdd(diff, diff, ss);
      }
      const auto delta = hn::Sqrt(ss);
      const auto noise = hn::Gt(delta, vtau);
      auto update = hn::Not(edge);
      if (noise_only) update = hn::And(update, noise);
      if (border[o]) update = hn::AndNot(noise, update);  // window-border rule
      const auto t = hn::Sub(vtau, delta);
      const auto w = hn::IfThenElseZero(update, hn::Mul(t, t));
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

void GatherImproved(const Grid& g, const Planes& p, const float* const* self, float* const* out,
                    float tau, bool soft, float self_weight, std::size_t q, std::size_t j0,
                    std::size_t j1) {
  const DF d;
  const std::size_t lanes = hn::Lanes(d);
  const int C = p.channels;
  const std::size_t sb = g.s_base(q);
  const std::size_t mb = g.md_base(q);
  const std::size_t rb = q * g.line;
  const std::size_t n = g.window_size;
  const std::ptrdiff_t* off = g.offset.data();
  const auto vtau = hn::Set(d, tau);
  const auto inv_tau = hn::Set(d, tau > 0 ? 1.0f / tau : 0.0f);
  const auto one = hn::Set(d, 1.0f);
  const auto zero = hn::Zero(d);
  const auto vself = hn::Set(d, self_weight);
  HWY_ALIGN float sample[kMaxChannels * kMaxLanesF];
  HWY_ALIGN float theta[kMaxChannels * kMaxLanesF];
  for (std::size_t j = j0; j < j1; j += lanes) {
    const std::size_t count = std::min(lanes, j1 - j);
    for (int c = 0; c < C; ++c) {
      hn::Store(hn::LoadU(d, p.s[c] + sb + j), d, sample + c * lanes);
      HWY_ALIGN float init[kMaxLanesF] = {};
      std::memcpy(init, self[c] + rb + j, count * sizeof(float));
      hn::Store(hn::Mul(vself, hn::Load(d, init)), d, theta + c * lanes);
    }
    auto omega = vself;
    for (std::size_t o = 0; o < n; ++o) {
      const std::size_t xm = mb + j - off[o];
      const auto dm = hn::LoadU(d, p.d + xm);
      const auto edge = hn::Gt(dm, vtau);
      if (hn::AllTrue(d, edge)) continue;
      auto gw = hn::IfThenZeroElse(edge, one);
      if (soft) {
        const auto r = hn::Mul(dm, inv_tau);
        const auto u = hn::Max(hn::NegMulAdd(r, r, one), zero);  // (1 - r^2)_+
        gw = hn::IfThenZeroElse(edge, hn::Mul(u, u));
      }
      auto ss = hn::Zero(d);
      for (int c = 0; c < C; ++c) {
        const auto diff = hn::Sub(hn::Load(d, sample + c * lanes), hn::LoadU(d, p.m[c] + xm));
        ss = hn::MulAdd(diff, diff, ss);
      }
      const auto t = hn::Max(hn::Sub(vtau, hn::Sqrt(ss)), zero);
      const auto w = hn::Mul(hn::Mul(t, t), gw);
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

void BoxMedian(const Grid& g, const float* padded, float* out, std::size_t q, std::size_t j0,
               std::size_t j1) {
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

}  // namespace HWY_NAMESPACE
}  // namespace aploop::epf::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace aploop::epf::detail {

HWY_EXPORT(WindowStats);
HWY_EXPORT(GatherReference);
HWY_EXPORT(GatherImproved);
HWY_EXPORT(BoxMedian);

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

}  // namespace aploop::epf::detail
#endif
