// The improved (default) mode on cases with known answers.
#include <gtest/gtest.h>

#include "aploop/epf/filter.hpp"
#include "test_util.hpp"

namespace aploop::epf {
namespace {

TEST(Improved, RemovesImpulsesAndGaussianNoiseKeepsTheEdge) {
  Array clean;
  const Array noisy = testing::noisy_step(120, 160, 3, 5.0f, 0.04, 21, &clean);
  Summary s;
  const Array out = filter(noisy, Options{}, &s);
  const double before = testing::rmse(noisy, clean);
  const double after = testing::rmse(out, clean);
  EXPECT_GT(before, 15.0);
  EXPECT_LT(after, 2.0) << s.brief();
  EXPECT_GT(s.outliers, noisy.data.size() * 3 / 100);
  EXPECT_NEAR(s.noise_sigma, 5.0, 1.0);
  // The edge stays sharp: the two columns next to it keep their side's value.
  for (std::size_t r = 10; r < 110; ++r) {
    const std::size_t left = (r * 160 + 79) * 3;
    const std::size_t right = (r * 160 + 80) * 3;
    EXPECT_NEAR(out.data[left], 60.0f, 12.0f);
    EXPECT_NEAR(out.data[right], 180.0f, 12.0f);
  }
}

TEST(Improved, ReferenceAtThesisSettingsBarelyDenoisesTheSameData) {
  // Documents the reason for the improved mode (docs/epf.md): impulses inflate
  // delta_m so that tau = 10 marks nearly every window as an edge.
  Array clean;
  const Array noisy = testing::noisy_step(120, 160, 3, 5.0f, 0.04, 21, &clean);
  Options o;
  o.mode = Mode::kReference;
  Summary s;
  const Array out = filter(noisy, o, &s);
  EXPECT_GT(static_cast<double>(s.edge_windows), 0.9 * static_cast<double>(s.windows));
  EXPECT_GT(testing::rmse(out, clean), 0.8 * testing::rmse(noisy, clean));
}

TEST(Improved, NoiseFreeDataWithImpulsesKeepsItsDetail) {
  // A fine checkerboard of 1-pixel squares must survive: the estimated sigma
  // is tiny, tau follows it, and only the impulses are replaced.
  Array a({64, 64}, 1);
  for (std::size_t r = 0; r < 64; ++r)
    for (std::size_t c = 0; c < 64; ++c)
      a.data[r * 64 + c] = ((r / 4 + c / 4) % 2) ? 200.0f : 50.0f;
  Array noisy = a;
  noisy.data[33 * 64 + 10] = 0.0f;
  noisy.data[12 * 64 + 50] = 255.0f;
  const Array out = filter(noisy, Options{});
  EXPECT_LT(testing::rmse(out, a), 1.0);
}

TEST(Improved, AblationSwitchesChangeTheResult) {
  Array clean;
  const Array noisy = testing::noisy_step(64, 64, 3, 5.0f, 0.04, 2, &clean);
  Options full;
  Options no_outlier;
  no_outlier.outlier_stage = false;
  EXPECT_LT(testing::rmse(filter(noisy, full), clean),
            0.5 * testing::rmse(filter(noisy, no_outlier), clean));
}

}  // namespace
}  // namespace aploop::epf
