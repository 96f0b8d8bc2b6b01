// End-to-end VO on short rendered flights: drift bounds, robustness.
#include "aploop/vo/odometry.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>

#include "aploop/eval/metrics.hpp"
#include "test_sequence.hpp"

namespace aploop::vo {
namespace {

struct Run {
  eval::Trajectory estimate;
  std::vector<FrameResult> results;
  OdometryCounters counters;
};

Run run(const testing::Sequence& s, const std::vector<cv::Mat>& frames,
        const std::vector<double>& stamps, const OdometryOptions& options = {}) {
  Odometry vo(*s.camera.model, s.camera.T_body_cam, options);
  Run r;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto res = vo.process(stamps[k], frames[k]);
    EXPECT_TRUE(res.pose.matrix().allFinite()) << "frame " << k;
    for (const auto& [t, pose] : res.backfill) {
      r.estimate.stamps.push_back(t);
      r.estimate.poses.push_back(pose);
    }
    if (res.pose_valid) {
      r.estimate.stamps.push_back(stamps[k]);
      r.estimate.poses.push_back(res.pose);
    }
    if (std::getenv("APLOOP_VO_DEBUG")) {
      std::cout << k << " state " << static_cast<int>(res.state) << " valid " << res.pose_valid
                << " tracks " << res.tracks << " solved " << res.solved << " new "
                << res.new_features << " rms " << res.rms_px << " " << res.event << "\n";
    }
    r.results.push_back(res);
  }
  r.counters = vo.counters();
  const auto timing = vo.timer().stats("total");
  std::cout << "  frames " << frames.size() << ", total median " << timing.median_ms << " ms\n";
  if (std::getenv("APLOOP_VO_DEBUG")) std::cout << vo.timer().to_json();
  return r;
}

eval::EvalResult evaluate_sim3(const testing::Sequence& s, const eval::Trajectory& est) {
  eval::EvalOptions options;
  options.alignment = eval::Alignment::sim3;
  return eval::evaluate(s.ground_truth(), est, options);
}

const testing::Sequence& indoor() {
  static const testing::Sequence s = testing::render_sequence("indoor", 2.9);
  return s;
}

TEST(Odometry, ShortIndoorFlightHasSmallDrift) {
  const auto& s = indoor();
  const auto r = run(s, s.frames, s.stamps);
  const auto e = evaluate_sim3(s, r.estimate);
  ASSERT_EQ(e.status, eval::EvalStatus::ok) << e.message;
  std::cout << "  matched " << e.matched << "/" << s.frames.size() << ", path " << e.path_length_m
            << " m, ATE " << e.ate_rmse_m << " m, final displacement " << e.final_displacement_m
            << " m, drift " << e.drift_percent << " %, losses " << r.counters.losses << "\n";
  EXPECT_GE(e.matched, s.frames.size() * 8 / 10);
  EXPECT_EQ(r.counters.losses, 0u);
  EXPECT_LT(e.ate_rmse_m, 0.01);
  EXPECT_LT(e.drift_percent, 1.5);
}

}  // namespace
}  // namespace aploop::vo
