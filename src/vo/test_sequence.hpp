#pragma once
// Test helper: a short rendered flight in memory (frames, ground truth),
// straight from aploop::sim, so VO tests need no files.

#include <vector>

#include "aploop/camera/catalog.hpp"
#include "aploop/eval/trajectory.hpp"
#include "aploop/sim/flight_trajectory.hpp"
#include "aploop/sim/renderer.hpp"
#include "aploop/sim/scene_catalog.hpp"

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

}  // namespace aploop::vo::testing
