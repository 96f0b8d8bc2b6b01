#pragma once
// Test helper: a short rendered flight in memory (frames, ground truth),
// straight from aploop::sim, so VO tests need no files.

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <optional>
#include <vector>

#include "aploop/camera/catalog.hpp"
#include "aploop/eval/metrics.hpp"
#include "aploop/eval/trajectory.hpp"
#include "aploop/sim/flight_trajectory.hpp"
#include "aploop/sim/renderer.hpp"
#include "aploop/sim/scene_catalog.hpp"
#include "aploop/vo/odometry.hpp"

namespace aploop::vo::testing {

struct Sequence {
  sim::SceneSpec spec;
  camera::MountedCamera camera;
  std::vector<double> stamps;
  std::vector<cv::Mat> frames;
  std::vector<Eigen::Isometry3d> truth;  ///< World <- body at each frame.
  [[nodiscard]] eval::Trajectory ground_truth() const {
    eval::Trajectory gt;
    for (std::size_t i = 0; i < stamps.size(); ++i) {
      gt.stamps.push_back(stamps[i]);
      gt.poses.push_back(truth[i]);
    }
    return gt;
  }
};

inline Sequence render_sequence(const std::string& scene, double duration, double rate_hz = 30.0,
                                const std::string& camera = "cata480") {
  Sequence s{
      sim::make_scene(scene, sim::Preset::kShort, 1), camera::make_camera(camera), {}, {}, {}};
  const sim::FlightTrajectory trajectory(s.spec.design, s.spec.duration);
  sim::RenderOptions options;
  options.supersampling = 1;  // speed: the VO tests do not need anti-aliasing
  const sim::Renderer renderer(s.spec.scene, s.camera, options);
  const int n = static_cast<int>(duration * rate_hz) + 1;
  for (int k = 0; k < n; ++k) {
    const double t = k / rate_hz;
    s.stamps.push_back(t);
    s.truth.push_back(trajectory.state(t).T_world_body);
    s.frames.push_back(renderer.render(trajectory, t, static_cast<std::size_t>(k)).image);
  }
  return s;
}

/// Short indoor flight (2.9 s: the short preset's abrupt stop at 3 s is
/// left to the robustness tests), rendered once per test binary.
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

inline const Sequence& indoor() {
  static const Sequence s = render_sequence("indoor", 2.9);
  return s;
}

}  // namespace aploop::vo::testing
