#pragma once
// Fault injection for any camera (the `camera-stop@T` of `aploop robot run
// --faults`): from a time on the graph clock the camera delivers nothing, as
// a camera whose cable or driver fails does; the stream does not end (a live
// camera that stops is not an end of file). What must react is downstream:
// the camera node's `timeout_s`, and the controller's "no fresh pose".

#include <memory>
#include <optional>
#include <string>

#include "aploop/robot/clock.hpp"
#include "aploop/vo/frame_source.hpp"

namespace aploop::robot {

class FaultyCamera final : public vo::FrameSource {
 public:
  /// `clock` must outlive the camera.
  FaultyCamera(std::shared_ptr<vo::FrameSource> camera, const Clock& clock, double stop_after_s);
  /// Nothing from stop_after_s on (the wrapped camera is not asked: a
  /// renderer stops costing CPU, as the dead camera would).
  std::optional<vo::Frame> next() override;
  [[nodiscard]] std::optional<std::size_t> total() const override { return camera_->total(); }
  [[nodiscard]] std::string describe() const override { return camera_->describe(); }

 private:
  std::shared_ptr<vo::FrameSource> camera_;
  const Clock& clock_;
  double stop_after_s_;
};

}  // namespace aploop::robot
