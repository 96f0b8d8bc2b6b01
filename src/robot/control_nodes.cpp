#include "aploop/robot/control_nodes.hpp"

#include <algorithm>

#include "aploop/core/log.hpp"

namespace aploop::robot {

VehicleNode::VehicleNode(std::string name, NodeOptions options, std::shared_ptr<SimVehicle> vehicle)
    : Node(std::move(name), options), vehicle_(std::move(vehicle)) {}

void VehicleNode::step(StepContext& ctx) {
  vehicle_->advance_to(ctx.clock.now());
  // The truth at 100 Hz is plenty for the trajectory file.
  if (steps_++ % 10 == 0) truth.publish(vehicle_->time(), vehicle_->true_pose());
}

PoseFixNode::PoseFixNode(std::string name, NodeOptions options, std::shared_ptr<SimVehicle> vehicle,
                         double dropout_s)
    : Node(std::move(name), options), vehicle_(std::move(vehicle)), dropout_s_(dropout_s) {}

void PoseFixNode::step(StepContext& ctx) {
  const double now = ctx.clock.now();
  if (start_ < 0) start_ = now;
  if (now - start_ >= dropout_s_) return;
  const auto [t, pose] = vehicle_->pose_fix();
  out.publish(t, pose);
}

EstimatorNode::EstimatorNode(std::string name, NodeOptions options, PoseImuFilterOptions filter)
    : Node(std::move(name), options), filter_(filter) {}

void EstimatorNode::step(StepContext&) {
  // Fixes first (they are older than the IMU samples that woke us), then
  // the IMU in order.
  while (auto p = pose.take()) {
    filter_.correct(p->stamp, p->value);
    fix_stamp_ = p->stamp;
    has_fix_ = true;
  }
  bool any = false;
  while (auto m = imu.take()) {
    filter_.predict(m->value);
    any = true;
  }
  if (!any || !has_fix_) return;
  state.publish(fix_stamp_, filter_.state());
  Pose T = Pose::Identity();
  T.linear() = filter_.state().q_world_body.toRotationMatrix();
  T.translation() = filter_.state().p_world;
  estimate.publish(filter_.state().t, T);
}

EvoEkfNode::EvoEkfNode(std::string name, NodeOptions options, EvoEkfOptions filter,
                       const Eigen::Vector3d& start_position, double start_yaw)
    : Node(std::move(name), options), filter_(std::move(filter), start_position, start_yaw) {}

void EvoEkfNode::step(StepContext& ctx) {
  // The IMU first: a vision measurement is older than the samples queued
  // with it, and the replay needs them in the buffer.
  bool any = false;
  while (auto m = imu.take()) {
    vo::ImuSample s;
    s.t = m->value.t;
    s.gyro = m->value.gyro;
    s.accel = m->value.accel;
    filter_.add_imu(s);
    any = true;
  }
  while (auto m = evo.take()) {
    ctx.record_latency(m->stamp);  // exposure -> fused (or refused)
    if (auto problem = filter_.add_vision(m->value); problem && *problem != last_problem_) {
      last_problem_ = *problem;
      ctx.report_fault(*problem);
    }
  }
  // Gating every motion means the filter has diverged from EVO (only a
  // restart helps); said once per run of gated motions.
  const long gated = filter_.current().counters().vo_consecutive_gated;
  if (gated >= 10 && !diverged_reported_) {
    diverged_reported_ = true;
    ctx.report_fault("EKF gated " + std::to_string(gated) + " EVO motions in a row: diverged");
  } else if (gated == 0) {
    diverged_reported_ = false;
  }
  if (!any || !filter_.ready()) return;
  const EstimatedState e = filter_.state();
  state.publish(filter_.vision_stamp(), e);
  Pose T = Pose::Identity();
  T.linear() = e.q_world_body.toRotationMatrix();
  T.translation() = e.p_world;
  estimate.publish(e.t, T);
}

EvoEkfNode::~EvoEkfNode() {
  const EvoEkfCounters& c = filter_.counters();
  APLOOP_LOG(info, name() + ": " + std::to_string(c.vision) + " EVO results, " +
                       std::to_string(c.motions_fused) + " motions fused, " +
                       std::to_string(c.motions_gated) + " gated, " +
                       std::to_string(c.motions_refused) + " refused, " + std::to_string(c.stale) +
                       " stale, " + std::to_string(c.segments) + " segments; scale " +
                       std::to_string(filter_.scale()));
}

ControllerNode::ControllerNode(std::string name, NodeOptions options,
                               QuadControllerOptions controller,
                               std::shared_ptr<const sim::FlightTrajectory> path,
                               FlightSupervisorOptions supervisor)
    : Node(std::move(name), options),
      controller_(std::move(controller)),
      supervisor_(supervisor),
      path_(std::move(path)) {}

void ControllerNode::step(StepContext& ctx) {
  if (auto s = in.take_latest()) latest_ = std::move(s);
  if (!latest_) return;
  const double now = ctx.clock.now();
  if (start_ < 0) start_ = last_ = now;
  const double dt = std::clamp(now - last_, 1e-4, 0.05);
  last_ = now;
  const double t = std::min(now - start_, path_->duration());
  PathSetpoint sp;
  sp.p_world = path_->position(t);
  const bool flying = now - start_ < path_->duration();
  if (flying) {
    sp.v_world = path_->position(t, 1);
    sp.a_world = path_->position(t, 2);
  }
  sp.yaw = path_->yaw(t);
  if (steps_++ % 4 == 0) {
    Pose T = Pose::Identity();
    T.linear() = Eigen::AngleAxisd(sp.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = sp.p_world;
    setpoint.publish(now, T);
  }
  const ControlOutput c =
      supervisor_.control(controller_, sp, latest_->value, latest_->stamp, now, dt);
  if (supervisor_.landing() && !landing_reported_) {
    landing_reported_ = true;
    ctx.report_fault("no fresh pose for " + std::to_string(now - latest_->stamp) +
                     " s: landing where it is");
  }
  if (supervisor_.halted() && !halt_reported_) {
    halt_reported_ = true;
    ctx.report_fault("landed: motors off");
  }
  out.publish(latest_->stamp, c);
}

MixerNode::MixerNode(std::string name, NodeOptions options, QuadMixerOptions mixer)
    : Node(std::move(name), options), mixer_(mixer), voltage_(mixer.full_voltage) {}

void MixerNode::step(StepContext&) {
  if (auto b = battery.take_latest()) voltage_ = b->value.voltage_v;
  if (auto w = in.take_latest()) {
    const MixerOutput m = mixer_.mix(w->value.thrust, w->value.torque, voltage_);
    out.publish(w->stamp, Throttle(m.throttle.begin(), m.throttle.end()));
  }
}

}  // namespace aploop::robot
