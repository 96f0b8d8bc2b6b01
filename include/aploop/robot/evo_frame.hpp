#pragma once
// What the evo node tells consumers that need more than its pose (the
// fleet's keyframe_publish node, issue 13): every processed frame with its
// image, EVO's result and the features it tracks now, and the camera that
// saw it (for projecting and describing the features).

#include <memory>
#include <vector>

#include "aploop/camera/catalog.hpp"
#include "aploop/vo/odometry.hpp"

namespace aploop::robot {

struct EvoFrame {
  double t = 0;
  cv::Mat grey;  ///< Shared with the camera's frame (no copy).
  vo::FrameResult result;
  std::vector<vo::TrackedFeature> tracks;  ///< vo::Odometry::tracked_features() after it.
  std::shared_ptr<const camera::MountedCamera> camera;
};

}  // namespace aploop::robot
