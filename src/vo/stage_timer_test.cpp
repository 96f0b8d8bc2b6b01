#include "aploop/vo/stage_timer.hpp"

#include <gtest/gtest.h>

namespace aploop::vo {

TEST(StageTimer, MedianAndQuantilesOfKnownSamples) {
  StageTimer timer;
  for (double ms : {5.0, 1.0, 3.0, 2.0, 4.0}) timer.add("flow", ms);
  const auto s = timer.stats("flow");
  EXPECT_EQ(s.count, 5u);
  EXPECT_DOUBLE_EQ(s.median_ms, 3.0);
  EXPECT_DOUBLE_EQ(s.mean_ms, 3.0);
  EXPECT_NEAR(s.p10_ms, 1.4, 1e-12);
  EXPECT_NEAR(s.p90_ms, 4.6, 1e-12);
  EXPECT_EQ(timer.stats("missing").count, 0u);
}

TEST(StageTimer, ScopedStageRecordsOnce) {
  StageTimer timer;
  {
    ScopedStage stage(timer, "total");
    const double first = stage.stop();
    EXPECT_GE(first, 0.0);
    EXPECT_EQ(stage.stop(), first);
  }
  EXPECT_EQ(timer.stats("total").count, 1u);
  EXPECT_NE(timer.to_json().find("\"total\""), std::string::npos);
}

}  // namespace aploop::vo
