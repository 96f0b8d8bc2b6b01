#pragma once
// Private to the vo module. The camera pose and stamp of every frame the
// odometry used (index = frame number of the segment-independent count), the
// one place the window's poses live: tracks refer to frames by index.

#include <Eigen/Geometry>
#include <vector>

namespace aploop::vo {

struct FrameHistory {
  std::vector<Eigen::Isometry3d> T_world_cam;  ///< Per used frame.
  std::vector<double> stamps;                  ///< Per used frame [s].
  int current = -1;                            ///< Index of the newest frame.

  /// Starts frame `current + 1` at `t`, its pose guessed as the previous one
  /// (or `first` for the very first frame).
  void push(double t, const Eigen::Isometry3d& first) {
    ++current;
    stamps.push_back(t);
    T_world_cam.push_back(current > 0 ? T_world_cam[current - 1] : first);
  }
};

}  // namespace aploop::vo
