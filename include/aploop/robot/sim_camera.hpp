#pragma once
// The simulated camera: sim's renderer at the true pose of the flight at the
// graph clock's time, as a vo::FrameSource like the V4L2, video-file and
// image-folder cameras (vo/frame_source.hpp), so EVO sees one input type.

#include <cstddef>
#include <functional>
#include <limits>
#include <optional>

#include "aploop/robot/clock.hpp"
#include "aploop/sim/renderer.hpp"
#include "aploop/vo/frame_source.hpp"

namespace aploop::robot {

class SimCamera final : public vo::FrameSource {
 public:
  /// Where the body is at a time; nothing once the flight is over.
  using PoseAt = std::function<std::optional<Eigen::Isometry3d>(double t)>;
  /// `renderer` must outlive the camera. Renders at pose_at(clock.now()).
  SimCamera(const sim::Renderer& renderer, PoseAt pose_at, const Clock& clock);
  /// Along a designed flight (open loop); `truth` must outlive the camera.
  SimCamera(const sim::Renderer& renderer, const sim::FlightTrajectory& truth, const Clock& clock);
  /// Renders the view at clock.now(); nothing once the flight is over.
  std::optional<vo::Frame> next() override;
  /// Injected fault: no frame from time `t` on [s, graph clock] (the camera
  /// stops; the stream does not end, it just delivers nothing).
  void stop_after(double t) { stop_after_s_ = t; }
  [[nodiscard]] std::string describe() const override { return "simulated camera"; }

 private:
  const sim::Renderer& renderer_;
  PoseAt pose_at_;
  const Clock& clock_;
  std::size_t index_ = 0;
  double stop_after_s_ = std::numeric_limits<double>::infinity();
};

}  // namespace aploop::robot
