// The window's initialisation acceptance (issue 14): on urban canyon seed 2
// the attempts from 4.6 s gave 7.88, 8.31, 8.75, ... m per VO unit (each new
// keyframe 4-5 % higher) and the old rule, two consecutive attempts within
// 5 %, accepted 8.75, about 33 % low. A run that keeps rising must not count
// as agreement; a settled one must.
#include "window_feeder.hpp"

#include <gtest/gtest.h>

#include <deque>

namespace aploop::vo {
namespace {

TEST(InitScalesAgree, ARisingRunIsNotAgreement) {
  const WindowOptions o;  // 5 % over 3 attempts
  EXPECT_FALSE(init_scales_agree({7.88, 8.31, 8.75}, o));
  EXPECT_FALSE(init_scales_agree({8.31, 8.75, 9.16}, o));
}

TEST(InitScalesAgree, SettledAttemptsAgree) {
  const WindowOptions o;
  EXPECT_TRUE(init_scales_agree({11.0, 11.2, 11.1}, o));
  EXPECT_TRUE(init_scales_agree({12.0, 12.25, 12.5}, o));  // 2 % a step: within the band
}

TEST(InitScalesAgree, NeedsEnoughAttempts) {
  const WindowOptions o;
  EXPECT_FALSE(init_scales_agree({11.0, 11.0}, o));
  WindowOptions two = o;
  two.init_agreement_attempts = 2;
  EXPECT_TRUE(init_scales_agree({11.0, 11.0}, two));
  EXPECT_TRUE(init_scales_agree({8.4, 8.75}, two));  // the old rule accepted such a pair
}

}  // namespace
}  // namespace aploop::vo
