#include "aploop/core/stats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace aploop {
namespace {

TEST(Stats, MedianOddEvenEmpty) {
  EXPECT_DOUBLE_EQ(median(std::vector<double>{3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(median(std::vector<double>{4, 1, 3, 2}), 2.5);
  EXPECT_TRUE(std::isnan(median(std::vector<double>{})));
}

TEST(Stats, MadIgnoresOutliers) {
  const std::vector<double> v = {1, 2, 3, 4, 5, 1000};
  EXPECT_DOUBLE_EQ(median(v), 3.5);
  EXPECT_DOUBLE_EQ(median_absolute_deviation(v), 1.5);
  EXPECT_NEAR(robust_sigma(v), 1.4826 * 1.5, 1e-12);
}

TEST(Stats, Percentile) {
  const std::vector<double> v = {10, 20, 30, 40, 50};
  EXPECT_DOUBLE_EQ(percentile(v, 0), 10);
  EXPECT_DOUBLE_EQ(percentile(v, 100), 50);
  EXPECT_DOUBLE_EQ(percentile(v, 50), 30);
  EXPECT_DOUBLE_EQ(percentile(v, 90), 46);
}

}  // namespace
}  // namespace aploop
