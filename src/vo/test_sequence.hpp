#pragma once
// Test helper: runs Odometry over a rendered test flight (test_flights.hpp,
// cached once per ctest run) and evaluates it.

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <optional>
#include <vector>

#include "aploop/eval/metrics.hpp"
#include "aploop/eval/trajectory.hpp"
#include "aploop/vo/odometry.hpp"
#include "test_flights.hpp"

namespace aploop::vo::testing {

/// The result of Odometry over a sequence.
struct Run {
  eval::Trajectory estimate;
  std::vector<FrameResult> results;
  OdometryCounters counters;
};

inline Run run(const Sequence& s, const std::vector<cv::Mat>& frames,
               const std::vector<double>& stamps, const OdometryOptions& options = {},
               const std::vector<std::optional<Eigen::Quaterniond>>& gyro = {}) {
  Odometry vo(*s.camera.model, s.camera.T_body_cam, options);
  Run r;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto res = vo.process(stamps[k], frames[k], k < gyro.size() ? gyro[k] : std::nullopt);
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
                << " tracked " << res.tracked << " tracks " << res.tracks << " solved "
                << res.solved << " new " << res.new_features << " rms " << res.rms_px << " "
                << res.event << "\n";
    }
    r.results.push_back(res);
  }
  r.counters = vo.counters();
  const auto timing = vo.timer().stats("total");
  std::cout << "  frames " << frames.size() << ", total median " << timing.median_ms << " ms\n";
  if (std::getenv("APLOOP_VO_DEBUG")) std::cout << vo.timer().to_json();
  return r;
}

inline eval::EvalResult evaluate_sim3(const Sequence& s, const eval::Trajectory& est) {
  eval::EvalOptions options;
  options.alignment = eval::Alignment::sim3;
  return eval::evaluate(s.ground_truth(), est, options);
}

/// The indoor test flight (test_flights.cpp), from the test-data cache.
inline const Sequence& indoor() {
  static const Sequence s = cached_sequence(test_flight("indoor"));
  return s;
}

}  // namespace aploop::vo::testing
