// Invariants every EPF mode must keep (design.md): a constant signal stays
// constant, the 1-D and N-d paths agree, results do not depend on the
// thread count, and bad options are refused with a message naming the field.
// Each runs once per Highway target the CPU supports and the kernels were
// compiled for (the test name ends in the target, e.g. Improved_AVX2), and
// the targets must agree with each other.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>
#include <tuple>

#include "aploop/core/error.hpp"
#include "aploop/epf/filter.hpp"
#include "test_util.hpp"

namespace aploop::epf {
namespace {

Options with_mode(Mode m) {
  Options o;
  o.mode = m;
  return o;
}

// (mode, Highway target): the kernels run on that target for the test.
class EveryMode : public ::testing::TestWithParam<std::tuple<Mode, std::int64_t>> {
 protected:
  [[nodiscard]] Mode mode() const { return std::get<0>(GetParam()); }
  [[nodiscard]] std::int64_t target() const { return std::get<1>(GetParam()); }
  void SetUp() override { ASSERT_EQ(detail::dispatched_target(), target()); }

 private:
  testing::ScopedHighwayTarget scoped_{std::get<1>(GetParam())};
};

std::string mode_name(Mode m) { return m == Mode::kReference ? "Reference" : "Improved"; }

TEST_P(EveryMode, ConstantStaysConstant) {
  for (const auto& shape : std::vector<std::vector<std::size_t>>{{200}, {40, 30}, {12, 13, 14}}) {
    Array a(shape, 3);
    for (std::size_t i = 0; i < a.data.size(); ++i) a.data[i] = 17.0f + static_cast<float>(i % 3);
    const Array out = filter(a, with_mode(mode()));
    for (std::size_t i = 0; i < a.data.size(); ++i) ASSERT_NEAR(out.data[i], a.data[i], 1e-4) << i;
  }
}

TEST_P(EveryMode, OneDAndNdPathsAgree) {
  Options o = with_mode(mode());
  o.tau = 20;
  o.noise_sigma = 4;  // fixed, so both calls use the same statistics
  const Array signal = testing::noisy_step(1, 257, 2, 4.0f, 0.05, 3);
  Array as_1d = signal;
  as_1d.shape = {257};
  Array as_2d = signal;  // a 1 x 257 image with a 1 x 9 window
  as_2d.shape = {1, 257};
  Array as_3d = signal;  // a 1 x 1 x 257 volume
  as_3d.shape = {1, 1, 257};
  o.window = {9};
  const Array a = filter(as_1d, o);
  o.window = {1, 9};
  const Array b = filter(as_2d, o);
  o.window = {1, 1, 9};
  const Array c = filter(as_3d, o);
  for (std::size_t i = 0; i < a.data.size(); ++i) {
    ASSERT_NEAR(a.data[i], b.data[i], 1e-4);
    ASSERT_NEAR(b.data[i], c.data[i], 1e-4);
  }
}

TEST_P(EveryMode, ThreadCountDoesNotChangeResults) {
  const Array in = testing::noisy_step(97, 131, 3, 5.0f, 0.04, 5);
  Options o = with_mode(mode());
  o.threads = 1;
  const Array one = filter(in, o);
  for (int t : {2, 3, 8}) {
    o.threads = t;
    const Array many = filter(in, o);
    ASSERT_EQ(one.data, many.data) << t << " threads";
  }
}

TEST_P(EveryMode, RejectsBadOptionsNamingTheField) {
  const Array in = testing::noisy_step(20, 20, 3, 5.0f, 0, 1);
  auto expect = [&](Options o, const std::string& field, const Array* data = nullptr) {
    try {
      (void)filter(data ? *data : in, o);
      FAIL() << "accepted bad " << field;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  Options o = with_mode(mode());
  o.window = {0};
  expect(o, "window");
  o.window = {21};
  expect(o, "epf.window[0] = 21: must be <= the data's size on axis 0 (20)");
  o.window = {3, 3, 3};
  expect(o, "window");
  o = with_mode(mode());
  o.tau = -1;
  expect(o, "epf.tau = -1: must be");
  o.tau = std::numeric_limits<double>::infinity();
  expect(o, "tau");
  o = with_mode(mode());
  o.smooth_kernel = 4;
  expect(o, "epf.smooth_kernel = 4: must be odd");
  Array nan = in;
  nan.data[7] = std::numeric_limits<float>::quiet_NaN();
  expect(with_mode(mode()), "NaN", &nan);
}

INSTANTIATE_TEST_SUITE_P(ModesAndTargets, EveryMode,
                         ::testing::Combine(::testing::Values(Mode::kReference, Mode::kImproved),
                                            ::testing::ValuesIn(detail::available_targets())),
                         [](const auto& info) {
                           return mode_name(std::get<0>(info.param)) + "_" +
                                  testing::target_label(std::get<1>(info.param));
                         });

// Every target gives the result of the best one, within float rounding: the
// targets differ only in the order of the float sums (lane counts).
TEST(EveryTarget, AgreesWithTheBestTarget) {
  const auto targets = detail::available_targets();
  ASSERT_FALSE(targets.empty());
  const Array image = testing::noisy_step(61, 67, 3, 5.0f, 0.04, 21);
  const Array signal = testing::random_array({517}, 2, 22);
  const Array volume = testing::random_array({12, 13, 14}, 1, 23);
  for (const Mode m : {Mode::kReference, Mode::kImproved}) {
    for (const Array* in : {&image, &signal, &volume}) {
      std::vector<Array> results;
      for (const std::int64_t t : targets) {
        const testing::ScopedHighwayTarget scoped(t);
        ASSERT_EQ(detail::dispatched_target(), t);
        results.push_back(filter(*in, with_mode(m)));
      }
      for (std::size_t k = 1; k < targets.size(); ++k) {
        double worst = 0;
        for (std::size_t i = 0; i < in->data.size(); ++i) {
          worst = std::max(worst,
                           std::abs(static_cast<double>(results[k].data[i]) - results[0].data[i]));
        }
        std::cout << "[ target   ] " << mode_name(m) << " " << in->dims()
                  << "-d: " << detail::target_name(targets[k]) << " vs "
                  << detail::target_name(targets[0]) << ": largest difference " << worst << "\n";
        // The spec test's bound for float32 accumulation on 0..255 data.
        EXPECT_LT(worst, 1e-2) << mode_name(m) << " " << in->dims() << "-d, "
                               << detail::target_name(targets[k]) << " vs "
                               << detail::target_name(targets[0]);
      }
    }
  }
}

// The kernels must run on a SIMD instruction set of the CPU, never on
// Highway's portable fallbacks: on a Pi (aarch64) NEON, or SVE/SVE2 where the
// CPU has them; on x86 SSE4/AVX2/AVX-512. `make test-arm64` prints this
// line to show the target qemu's emulated CPU gets.
TEST(Highway, DispatchesToASimdTarget) {
  const std::string best = detail::target_name(detail::dispatched_target());
  std::cout << "[ highway  ] dispatches to " << best << " (compiled and supported:";
  for (const std::int64_t t : detail::available_targets())
    std::cout << " " << detail::target_name(t);
  std::cout << ")\n";
  EXPECT_NE(best, "EMU128");
  EXPECT_NE(best, "SCALAR");
#if defined(__aarch64__)
  EXPECT_TRUE(best == "NEON" || best.rfind("SVE", 0) == 0) << best;
#endif
}

TEST(NoiseEstimate, RecoversSigmaOnStructuredDataWithImpulses) {
  for (float sigma : {2.0f, 5.0f, 10.0f}) {
    const Array in = testing::noisy_step(200, 200, 1, sigma, 0.04, 9);
    EXPECT_NEAR(estimate_noise_sigma(in), sigma, 0.15 * sigma);
  }
}

}  // namespace
}  // namespace aploop::epf

namespace aploop::epf {
namespace {

TEST_P(EveryMode, GenericChannelPathMatchesFixedOne) {
  // 3 channels run the register kernels, 6 the generic ones. Constant extra
  // channels add nothing to any distance, so the first three must agree.
  const Array rgb = testing::noisy_step(40, 50, 3, 5.0f, 0.04, 8);
  Array six({40, 50}, 6);
  for (std::size_t i = 0; i < rgb.samples(); ++i) {
    for (int c = 0; c < 6; ++c)
      six.data[i * 6 + static_cast<std::size_t>(c)] =
          c < 3 ? rgb.data[i * 3 + static_cast<std::size_t>(c)] : 42.0f;
  }
  Options o = with_mode(mode());
  o.tau = 25;
  o.noise_sigma = 5;
  o.value_range = 255;
  const Array a = filter(rgb, o);
  const Array b = filter(six, o);
  for (std::size_t i = 0; i < rgb.samples(); ++i) {
    for (std::size_t c = 0; c < 3; ++c)
      ASSERT_NEAR(a.data[i * 3 + c], b.data[i * 6 + c], 1e-3) << i;
    ASSERT_NEAR(b.data[i * 6 + 4], 42.0f, 1e-4);
  }
}

}  // namespace
}  // namespace aploop::epf
