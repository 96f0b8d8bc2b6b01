#include "aploop/robot/land_detector.hpp"

#include "aploop/core/validate.hpp"

namespace aploop::robot {

std::string LandDetectorOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.positive("touchdown_height", touchdown_height);
  v.non_negative("settle_s", settle_s);
  return v.message();
}

LandDetector::LandDetector(const sim::FlightTrajectory& path, LandDetectorOptions options)
    : options_(options),
      end_z_(path.position(path.duration()).z()),
      duration_(path.duration()),
      descent_from_(path.duration()) {
  require_valid(options_.validate());
  // Backwards from the end in 10 ms steps (the path's knots are 0.1 s apart)
  // to the last point above the touch-down height.
  constexpr double kStep = 0.01;
  bool climbed = false;
  for (double t = duration_; t >= 0.0 && !climbed; t -= kStep) {
    climbed = path.position(t).z() - end_z_ > options_.touchdown_height;
    if (!climbed) descent_from_ = t;
  }
  enabled_ = climbed && end_z_ <= path.position(0.0).z() + options_.touchdown_height;
}

bool LandDetector::update(double t, const EstimatedState& estimate) {
  if (!enabled_) return false;
  if (landed_at_) return true;
  const bool low = estimate.p_world.z() - end_z_ <= options_.touchdown_height;
  if ((t >= descent_from_ && low) || t >= duration_ + options_.settle_s) landed_at_ = t;
  return landed_at_.has_value();
}

}  // namespace aploop::robot
