#pragma once
// What EVO hands the EKF per frame it processed (the part of vo::FrameResult
// the fusion needs): the relative body motion since the previous frame with
// a pose, in VO units with its covariance, and whether the frame starts a new
// VO segment (start, loss: a new reference and a new arbitrary scale).

#include <optional>

#include "aploop/vo/vo_motion.hpp"

namespace aploop::robot {

struct EvoMeasurement {
  double t = 0.0;                      ///< Exposure time of the frame [s, graph clock].
  bool segment_start = false;          ///< Motions of the new segment are measured from here.
  bool tracking = false;               ///< EVO is tracking (false: initialising).
  bool skipped = false;                ///< EVO did not use the frame (bad image or stamp).
  std::optional<vo::VoMotion> motion;  ///< From the previous frame with a pose.
};

}  // namespace aploop::robot
