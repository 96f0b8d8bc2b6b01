#pragma once
// A simulated IMU's reading as a decimating IMU gives it out: the mean of
// the body rate and the specific force over the physics steps since the
// last reading. A point sample at the reading's rate misses a short event
// (the floor's 1 ms push at touch-down in 4 of 5 readings at 200 Hz out of
// 1 kHz physics), and an estimator integrating the IMU then loses that
// velocity change; the mean keeps it (issue 12). Shared by the graph's
// simulated quadrotor and the one-thread flight loop.

#include <Eigen/Core>
#include <utility>

namespace aploop::robot {

class ImuDecimator {
 public:
  /// One physics step's body rate and specific force.
  void add(const Eigen::Vector3d& rate, const Eigen::Vector3d& force) {
    rate_sum_ += rate;
    force_sum_ += force;
    ++count_;
  }
  /// The means since the last reading (rate, force), or `now` when no step
  /// has been added since; starts the next reading.
  std::pair<Eigen::Vector3d, Eigen::Vector3d> take(
      const std::pair<Eigen::Vector3d, Eigen::Vector3d>& now) {
    std::pair<Eigen::Vector3d, Eigen::Vector3d> r = now;
    if (count_ > 0) r = {rate_sum_ / count_, force_sum_ / count_};
    rate_sum_.setZero();
    force_sum_.setZero();
    count_ = 0;
    return r;
  }

 private:
  Eigen::Vector3d rate_sum_ = Eigen::Vector3d::Zero(), force_sum_ = Eigen::Vector3d::Zero();
  int count_ = 0;
};

}  // namespace aploop::robot
