#include "aploop/robot/camera_fault.hpp"

#include "aploop/core/error.hpp"

namespace aploop::robot {

FaultyCamera::FaultyCamera(std::shared_ptr<vo::FrameSource> camera, const Clock& clock,
                           double stop_after_s)
    : camera_(std::move(camera)), clock_(clock), stop_after_s_(stop_after_s) {
  APLOOP_CHECK(camera_ != nullptr);
}

std::optional<vo::Frame> FaultyCamera::next() {
  if (clock_.now() >= stop_after_s_) return std::nullopt;
  return camera_->next();
}

}  // namespace aploop::robot
