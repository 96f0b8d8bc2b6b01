#include "aploop/robot/sim_camera.hpp"

#include <cmath>

namespace aploop::robot {

SimCamera::SimCamera(const sim::Renderer& renderer, PoseAt pose_at, const Clock& clock)
    : renderer_(renderer), pose_at_(std::move(pose_at)), clock_(clock) {}

SimCamera::SimCamera(const sim::Renderer& renderer, const sim::FlightTrajectory& truth,
                     const Clock& clock)
    : SimCamera(
          renderer,
          [&truth](double t) -> std::optional<Eigen::Isometry3d> {
            if (t > truth.duration()) return std::nullopt;
            return truth.state(t).T_world_body;
          },
          clock) {}

std::optional<vo::Frame> SimCamera::next() {
  const double t = clock_.now();
  if (t >= stop_after_s_) return std::nullopt;
  const std::optional<Eigen::Isometry3d> pose = pose_at_(t);
  if (!pose) return std::nullopt;
  vo::Frame f;
  f.t = t;
  f.stamp_ns = std::llround(t * 1e9);
  f.grey = renderer_.render(*pose, index_, t).image;
  f.name = "frame " + std::to_string(index_++);
  return f;
}

}  // namespace aploop::robot
