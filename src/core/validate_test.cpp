#include "aploop/core/validate.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace aploop {
namespace {

struct Inner {
  int max_iterations = 10;
  [[nodiscard]] std::string validate(std::string_view owner = "inner") const {
    Validator v(owner);
    v.positive("max_iterations", max_iterations);
    return v.message();
  }
};

struct Outer {
  double sigma = 1.0;
  std::string mode = "fast";
  Inner tracker;
  [[nodiscard]] std::string validate(std::string_view owner = "odometry") const {
    Validator v(owner);
    v.non_negative("sigma", sigma);
    v.check(mode == "fast" || mode == "slow", "mode", mode, "'fast' or 'slow'");
    v.nested(tracker.validate(v.child("tracker")));
    return v.message();
  }
};

TEST(Validator, ValidOptionsGiveNoMessage) { EXPECT_EQ(Outer{}.validate(), ""); }

TEST(Validator, NamesOwnerFieldValueAndConstraint) {
  Outer o;
  o.sigma = -2.5;
  EXPECT_EQ(o.validate(), "odometry.sigma = -2.5: must be >= 0");
  o.sigma = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(o.validate(), "odometry.sigma = nan: must be >= 0");
  o.sigma = 1;
  o.mode = "medium";
  EXPECT_EQ(o.validate(), "odometry.mode = 'medium': must be 'fast' or 'slow'");
}

TEST(Validator, NestedOptionsKeepTheirPath) {
  Outer o;
  o.tracker.max_iterations = 0;
  EXPECT_EQ(o.validate(), "odometry.tracker.max_iterations = 0: must be > 0");
  EXPECT_EQ(o.tracker.validate(), "inner.max_iterations = 0: must be > 0");
}

TEST(Validator, KeepsTheFirstProblem) {
  Validator v("o");
  v.positive("a", 0.0).positive("b", -1.0);
  EXPECT_EQ(v.message(), "o.a = 0: must be > 0");
  EXPECT_THROW(require_valid(v.message()), Error);
  EXPECT_NO_THROW(require_valid(""));
}

TEST(Validator, RangesAndFreeForm) {
  Validator v("render");
  v.in_range("gamma", 3.5, 0.1, 3.0);
  EXPECT_EQ(v.message(), "render.gamma = 3.5: must be in [0.1, 3]");
  Validator w("window");
  w.fail_if(true, "min_frames must not exceed max_frames");
  EXPECT_EQ(w.message(), "window: min_frames must not exceed max_frames");
}

}  // namespace
}  // namespace aploop
