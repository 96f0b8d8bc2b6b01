#include "aploop/robot/device_nodes.hpp"

#include <cmath>

#include "aploop/camera/catalog.hpp"
#include "aploop/core/error.hpp"
#include "aploop/core/text.hpp"
#include "aploop/vo/odometry.hpp"
#include "fault_text.hpp"

namespace aploop::robot {

ImuNode::ImuNode(std::string name, NodeOptions options, std::shared_ptr<Imu> imu, double timeout_s)
    : Node(std::move(name), options), imu_(std::move(imu)), timeout_s_(timeout_s) {
  APLOOP_CHECK(imu_ != nullptr);
}

void ImuNode::step(StepContext& ctx) {
  if (lost_) return;
  const double now = ctx.clock.now();
  if (last_sample_t_ < 0) last_sample_t_ = now;
  for (const ImuReading& r : imu_->read()) {
    if (!r.gyro.allFinite() || !r.accel.allFinite()) {
      lost_ = true;
      ctx.report_fault(imu_->describe() + ": non-finite sample at t = " + fault_seconds(r.t) +
                       " s: IMU lost");
      return;
    }
    out.publish(r.t, r);
    last_sample_t_ = now;
  }
  if (now - last_sample_t_ > timeout_s_) {
    lost_ = true;
    ctx.report_fault(imu_->describe() + ": no sample for " + fault_seconds(now - last_sample_t_) +
                     " s (stopped): IMU lost");
  }
}

CameraNode::CameraNode(std::string name, NodeOptions options,
                       std::shared_ptr<vo::FrameSource> camera, double timeout_s)
    : Node(std::move(name), options), camera_(std::move(camera)), timeout_s_(timeout_s) {
  APLOOP_CHECK(camera_ != nullptr);
}

void CameraNode::step(StepContext& ctx) {
  const double now = ctx.clock.now();
  if (last_frame_t_ < 0) last_frame_t_ = now;
  // Asked every step: a source that ended returns nothing again (cheap), a
  // live camera that stopped may come back.
  std::optional<vo::Frame> f = camera_->next();
  if (!f) {
    if (timeout_s_ > 0 && now - last_frame_t_ > timeout_s_ && !reported_) {
      reported_ = true;
      ctx.report_fault(camera_->describe() + ": no frame for " +
                       fault_seconds(now - last_frame_t_) + " s (stopped)");
    }
    return;
  }
  last_frame_t_ = now;
  const double t = f->t;
  // Exposure -> frame in memory (readout and transfer; for the simulated
  // camera the rendering, which a real camera does not have).
  ctx.record_latency(t);
  out.publish(t, std::move(*f));
}

SonarNode::SonarNode(std::string name, NodeOptions options, std::shared_ptr<Sonar> sonar)
    : Node(std::move(name), options), sonar_(std::move(sonar)) {}

void SonarNode::step(StepContext& ctx) {
  if (auto r = sonar_->measure()) out.publish(ctx.clock.now(), *r);
}

EncoderNode::EncoderNode(std::string name, NodeOptions options,
                         std::shared_ptr<WheelEncoder> encoder)
    : Node(std::move(name), options), encoder_(std::move(encoder)) {}

void EncoderNode::step(StepContext& ctx) {
  const EncoderReading r = encoder_->read();
  out.publish(ctx.clock.now(), r);
}

BatteryNode::BatteryNode(std::string name, NodeOptions options, std::shared_ptr<Battery> battery)
    : Node(std::move(name), options), battery_(std::move(battery)) {}

void BatteryNode::step(StepContext& ctx) { out.publish(ctx.clock.now(), battery_->read()); }

MotorNode::MotorNode(std::string name, NodeOptions options, std::shared_ptr<Motors> motors)
    : Node(std::move(name), options), motors_(std::move(motors)) {
  APLOOP_CHECK(motors_ != nullptr);
}

void MotorNode::step(StepContext& ctx) {
  if (auto m = in.take_latest()) {
    motors_->command(m->value);
    // Per sensor sample: its first command (exposure -> motor command). The
    // commands after it carry the same stamp until a newer sample is fused.
    if (m->stamp > last_stamp_) {
      ctx.record_latency(m->stamp);
      last_stamp_ = m->stamp;
    }
  }
}

TrajectoryRecorder::TrajectoryRecorder(std::string name) : Node(std::move(name), {}) {}

void TrajectoryRecorder::step(StepContext&) {
  while (auto m = in.take()) {
    std::lock_guard lock(mutex_);
    // TUM stamps strictly increase, written with 9 decimals: a stamp not
    // 1 ns after the last one is the same instant (in a lockstep run two
    // sums of periods such as 20 x 0.005 and 0.1 differ in the 17th digit),
    // and the first pose for it is kept.
    constexpr double kTumResolution = 1e-9;
    if (!trajectory_.stamps.empty() && m->stamp < trajectory_.stamps.back() + kTumResolution)
      continue;
    trajectory_.stamps.push_back(m->stamp);
    trajectory_.poses.push_back(m->value);
  }
}

eval::Trajectory TrajectoryRecorder::trajectory() const {
  std::lock_guard lock(mutex_);
  return trajectory_;
}

EvoNode::EvoNode(std::string name, NodeOptions options,
                 std::shared_ptr<camera::MountedCamera> camera)
    : Node(std::move(name), options),
      camera_(std::move(camera)),
      odometry_(std::make_unique<vo::Odometry>(*camera_->model, camera_->T_body_cam,
                                               vo::OdometryOptions{})) {}

EvoNode::~EvoNode() = default;

void EvoNode::step(StepContext& ctx) {
  // Latest-only input: a slow frame skips the backlog instead of lagging.
  if (auto f = in.take_latest()) {
    const vo::FrameResult r = odometry_->process(f->value.t, f->value.grey);
    if (frame_.connected())
      frame_.publish(
          f->stamp, EvoFrame{f->value.t, f->value.grey, r, odometry_->tracked_features(), camera_});
    ctx.record_latency(f->stamp);
    if (r.pose_valid) out.publish(f->stamp, r.pose);
    EvoMeasurement m;
    m.t = f->value.t;
    m.segment_start = r.segment_start;
    m.tracking = r.state == vo::TrackingState::tracking;
    m.skipped = r.skipped;
    m.motion = r.motion;
    motion.publish(f->stamp, std::move(m));
  }
}

}  // namespace aploop::robot
