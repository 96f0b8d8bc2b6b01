#include "run_collector.hpp"

#include "aploop/vo/ekf.hpp"

namespace aploop::vo {
namespace {

eval::Trajectory to_trajectory(const std::map<double, Eigen::Isometry3d>& poses) {
  eval::Trajectory t;
  for (const auto& [stamp, pose] : poses) {
    t.stamps.push_back(stamp);
    t.poses.push_back(pose);
  }
  return t;
}

}  // namespace

void RunCollector::add_vo(double t, const FrameResult& r) {
  if (!r.event.empty()) add_event(t, r.event);
  for (const auto& [stamp, pose] : r.backfill) vo_poses_[stamp] = pose;
  if (r.pose_valid) {
    vo_poses_[t] = r.pose;
    last_vo_pose_ = r.pose;
  }
}

void RunCollector::add_fused(double t, const Eigen::Isometry3d& pose, bool pose_valid) {
  fused_poses_[t] = pose;
  if (pose_valid) last_fused_pose_ = pose;
}

void RunCollector::add_fused_from_vo(const Eigen::Matrix3d& R, double scale) {
  for (const auto& [stamp, pose] : vo_poses_) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R * pose.linear();
    T.translation() = scale * (R * pose.translation());
    fused_poses_[stamp] = T;
  }
  if (last_vo_pose_) {
    last_fused_pose_ = fused_poses_.rbegin()->second;
    last_fused_pose_->linear() = R * last_vo_pose_->linear();
    last_fused_pose_->translation() = scale * (R * last_vo_pose_->translation());
  }
}

void RunCollector::finish(const Odometry& vo, const Ekf& ekf, RunResult& out) {
  for (const std::string stage : {"features", "flow", "motion", "depth", "epf"}) {
    for (double ms : vo.timer().samples(stage)) out.timer.add(stage, ms);
  }
  out.events = std::move(events_);
  out.counters = vo.counters();
  out.vo_trajectory = to_trajectory(vo_poses_);
  out.cloud = vo.map_points();
  if (!out.fused) {
    out.trajectory = out.vo_trajectory;
    return;
  }
  out.trajectory = to_trajectory(fused_poses_);
  out.ekf_counters = ekf.counters();
  out.final_scale = scale_.value_or(ekf.scale());
  // Points into the EKF world: the similarity that maps the last VO pose
  // onto the last fused pose, with the estimated scale.
  if (last_vo_pose_ && last_fused_pose_) {
    const double s = out.final_scale;
    const Eigen::Matrix3d r = last_fused_pose_->linear() * last_vo_pose_->linear().transpose();
    for (auto& p : out.cloud.points) {
      p.position =
          r * (s * (p.position - last_vo_pose_->translation())) + last_fused_pose_->translation();
      p.depth_sigma = static_cast<float>(p.depth_sigma * s);
    }
  }
}

}  // namespace aploop::vo
