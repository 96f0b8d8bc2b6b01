// End-to-end VO on short rendered flights: drift bounds, robustness.
#include "aploop/vo/odometry.hpp"

#include <gtest/gtest.h>

#include "aploop/core/error.hpp"
#include "test_sequence.hpp"

namespace aploop::vo {
namespace {

using testing::evaluate_sim3;
using testing::indoor;
using testing::run;

TEST(OdometryOptions, MessagesNameTheNestedOwner) {
  OdometryOptions o;
  EXPECT_EQ(o.validate(), "");
  o.detector.max_features = 0;
  EXPECT_EQ(o.validate(), "odometry.detector.max_features = 0: must be > 0");
  o = {};
  o.tracker.window_px = 10;
  EXPECT_EQ(o.validate(), "odometry.tracker.window_px = 10: must be odd and >= 5");
  o = {};
  o.init.min_inlier_ratio = 1.5;
  EXPECT_EQ(o.validate(), "odometry.init.min_inlier_ratio = 1.5: must be in (0, 1]");
  o = {};
  o.depth.window_correlation = 0.5;
  EXPECT_EQ(o.validate(), "odometry.depth.window_correlation = 0.5: must be >= 1");
  o = {};
  o.min_tracks = 5;
  EXPECT_EQ(o.validate(), "odometry.min_tracks = 5: must be >= motion.min_features (12)");
  const auto cam = camera::make_camera("cata480");
  EXPECT_THROW(Odometry(*cam.model, cam.T_body_cam, o), Error);
}

TEST(Odometry, ShortIndoorFlightHasSmallDrift) {
  const auto& s = indoor();
  const auto r = run(s, s.frames, s.stamps);
  const auto e = evaluate_sim3(s, r.estimate);
  ASSERT_EQ(e.status, eval::EvalStatus::ok) << e.message;
  std::cout << "  matched " << e.matched << "/" << s.frames.size() << ", path " << e.path_length_m
            << " m, ATE " << e.ate_rmse_m << " m, scale " << e.scale << ", final displacement "
            << e.final_displacement_m << " m, drift " << e.drift_percent << " %, losses "
            << r.counters.losses << "\n";
  EXPECT_GE(e.matched, s.frames.size() * 8 / 10);
  EXPECT_EQ(r.counters.losses, 0u);
  EXPECT_LT(e.ate_rmse_m, 0.01);
  EXPECT_LT(e.drift_percent, 1.5);
}

}  // namespace
}  // namespace aploop::vo
