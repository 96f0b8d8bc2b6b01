// The SIMD core of the reference mode against a plain transcription of the
// thesis's algorithm (../shared/spec/epf.md), window by window, in double.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <tuple>

#include "aploop/epf/filter.hpp"
#include "grid.hpp"
#include "test_util.hpp"

namespace aploop::epf {
namespace {
using detail::mirror;

/// Naive reference EPF on 1-D or 2-D data, straight from the spec.
Array naive_reference(const Array& in, const std::vector<int>& k, double tau, bool noise_only,
                      int kernel, double sigma) {
  const bool two_d = in.dims() == 2;
  const auto rows = static_cast<std::ptrdiff_t>(two_d ? in.shape[0] : 1);
  const auto cols = static_cast<std::ptrdiff_t>(two_d ? in.shape[1] : in.shape[0]);
  const int kr = two_d ? k[0] : 1;
  const int kc = two_d ? k[1] : k[0];
  const int C = in.channels;
  auto at = [&](const std::vector<double>& v, std::ptrdiff_t r, std::ptrdiff_t c, int ch) {
    return v[static_cast<std::size_t>((mirror(r, rows) * cols + mirror(c, cols)) * C + ch)];
  };
  // Gaussian pre-smoothing, separable, mirrored.
  std::vector<double> g(static_cast<std::size_t>(kernel));
  double gs = 0;
  for (int i = 0; i < kernel; ++i)
    gs += g[static_cast<std::size_t>(i)] =
        std::exp(-0.5 * (i - kernel / 2) * (i - kernel / 2) / (sigma * sigma));
  for (auto& w : g) w /= gs;
  std::vector<double> raw(in.data.begin(), in.data.end());
  std::vector<double> tmp(raw.size()), s(raw.size());
  for (std::ptrdiff_t r = 0; r < rows; ++r)
    for (std::ptrdiff_t c = 0; c < cols; ++c)
      for (int ch = 0; ch < C; ++ch) {
        double acc = 0;
        for (int t = 0; t < kernel; ++t)
          acc += g[static_cast<std::size_t>(t)] * at(raw, r, c + t - kernel / 2, ch);
        tmp[static_cast<std::size_t>((r * cols + c) * C + ch)] = acc;
      }
  for (std::ptrdiff_t r = 0; r < rows; ++r)
    for (std::ptrdiff_t c = 0; c < cols; ++c)
      for (int ch = 0; ch < C; ++ch) {
        double acc = 0;
        for (int t = 0; t < kernel; ++t)
          acc += g[static_cast<std::size_t>(t)] *
                 (rows > 1 ? at(tmp, r + t - kernel / 2, c, ch) : at(tmp, r, c, ch));
        s[static_cast<std::size_t>((r * cols + c) * C + ch)] = acc;
      }
  std::vector<double> theta = raw, omega(raw.size() / static_cast<std::size_t>(C), 1.0);
  const int lr = kr / 2, lc = kc / 2;
  const std::size_t n = static_cast<std::size_t>(kr * kc);
  for (std::ptrdiff_t r = 0; r < rows; ++r) {
    for (std::ptrdiff_t c = 0; c < cols; ++c) {
      std::vector<double> mean(static_cast<std::size_t>(C), 0.0);
      for (int a = -lr; a < kr - lr; ++a)
        for (int b = -lc; b < kc - lc; ++b)
          for (int ch = 0; ch < C; ++ch)
            mean[static_cast<std::size_t>(ch)] += at(s, r + a, c + b, ch) / static_cast<double>(n);
      std::vector<double> delta;
      double dm = 0;
      for (int a = -lr; a < kr - lr; ++a)
        for (int b = -lc; b < kc - lc; ++b) {
          double ss = 0;
          for (int ch = 0; ch < C; ++ch) {
            const double d = at(s, r + a, c + b, ch) - mean[static_cast<std::size_t>(ch)];
            ss += d * d;
          }
          delta.push_back(std::sqrt(ss));
          dm += std::sqrt(ss) / static_cast<double>(n);
        }
      if (dm > tau) continue;  // colour edge: nothing in this window is smoothed
      std::size_t idx = 0;
      for (int a = -lr; a < kr - lr; ++a)
        for (int b = -lc; b < kc - lc; ++b, ++idx) {
          const std::ptrdiff_t pr = r + a, pc = c + b;
          if (pr < 0 || pr >= rows || pc < 0 || pc >= cols) continue;
          const bool border = (kr > 1 && (a == -lr || a == kr - lr - 1)) ||
                              (kc > 1 && (b == -lc || b == kc - lc - 1));
          const bool noise = delta[idx] > tau;
          if (noise_only && !noise) continue;
          if (noise && border) continue;
          const double w = (tau - delta[idx]) * (tau - delta[idx]);
          const auto p = static_cast<std::size_t>(pr * cols + pc);
          omega[p] += w;
          for (int ch = 0; ch < C; ++ch)
            theta[p * static_cast<std::size_t>(C) + static_cast<std::size_t>(ch)] +=
                w * mean[static_cast<std::size_t>(ch)];
        }
    }
  }
  Array out = in;
  for (std::size_t i = 0; i < out.data.size(); ++i)
    out.data[i] = static_cast<float>(theta[i] / omega[i / static_cast<std::size_t>(C)]);
  return out;
}

struct Case {
  std::vector<std::size_t> shape;
  int channels;
  std::vector<int> window;
  double tau;
  bool noise_only;
};

// (case, Highway target): the SIMD kernels run on that target, so every
// instruction set the CPU supports is held to the spec.
class ReferenceMatchesSpec : public ::testing::TestWithParam<std::tuple<Case, std::int64_t>> {
 private:
  testing::ScopedHighwayTarget scoped_{std::get<1>(GetParam())};
};

TEST_P(ReferenceMatchesSpec, SampleBySample) {
  const Case& c = std::get<0>(GetParam());
  ASSERT_EQ(detail::dispatched_target(), std::get<1>(GetParam()));
  // Smooth data with small noise so that windows fall into all three classes.
  Array in = testing::noisy_step(c.shape.size() == 2 ? c.shape[0] : 1,
                                 c.shape.size() == 2 ? c.shape[1] : c.shape[0], c.channels, 6.0f,
                                 0.05, 11);
  in.shape = c.shape;
  Options o;
  o.mode = Mode::kReference;
  o.window = c.window;
  o.tau = c.tau;
  o.update = c.noise_only ? ReferenceUpdate::kNoiseOnly : ReferenceUpdate::kNoiseAndNeither;
  o.smooth_sigma = 0.8;  // a visible smoothing so the pre-smoothing is tested too
  Summary summary;
  const Array fast = filter(in, o, &summary);
  const Array slow = naive_reference(in, o.resolved_window(in.dims()), c.tau, c.noise_only,
                                     o.smooth_kernel, o.smooth_sigma);
  EXPECT_GT(summary.edge_windows, 0u);
  EXPECT_LT(summary.edge_windows, summary.windows);  // both classes present
  double worst = 0;
  std::size_t changed = 0;
  for (std::size_t i = 0; i < fast.data.size(); ++i) {
    worst = std::max(worst, std::abs(static_cast<double>(fast.data[i]) - slow.data[i]));
    changed += std::abs(slow.data[i] - in.data[i]) > 0.5f ? 1 : 0;
  }
  // float32 accumulation of up to N*C weighted means (weights up to tau^2)
  // against double: about 1e-7 * N relative, i.e. a few 1e-3 on 0..255.
  EXPECT_LT(worst, 1e-2) << "largest difference to the transcription of the spec";
  EXPECT_GT(changed, fast.data.size() / 20) << "the case must actually smooth something";
}

INSTANTIATE_TEST_SUITE_P(
    Windows, ReferenceMatchesSpec,
    ::testing::Combine(
        ::testing::Values(Case{{24, 31}, 3, {10}, 30.0, false}, Case{{24, 31}, 3, {10}, 30.0, true},
                          Case{{17, 23}, 1, {3, 5}, 12.0, false},
                          Case{{20, 20}, 4, {4, 7}, 40.0, false}, Case{{301}, 6, {11}, 45.0, false},
                          Case{{301}, 1, {11}, 25.0, true}, Case{{64, 40}, 3, {9, 8}, 25.0, false}),
        ::testing::ValuesIn(detail::available_targets())),
    [](const auto& info) {
      const Case& c = std::get<0>(info.param);
      std::string name =
          "d" + std::to_string(c.shape.size()) + "_c" + std::to_string(c.channels) + "_w";
      for (int k : c.window) name += std::to_string(k) + "_";
      return name + (c.noise_only ? "noise_only" : "noise_and_neither") + "_" +
             std::to_string(info.index) + "_" + testing::target_label(std::get<1>(info.param));
    });

}  // namespace
}  // namespace aploop::epf
