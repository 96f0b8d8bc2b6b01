#include "aploop/robot/control_nodes.hpp"

#include <algorithm>
#include <cmath>

#include "aploop/core/log.hpp"
#include "aploop/core/text.hpp"
#include "fault_text.hpp"

namespace aploop::robot {
namespace {

// After the IMU is lost: a vision pose as a state flagged imu_lost (for the
// controller's observer) and on the estimate trajectory.
void publish_vision_only(Output<EstimatedState>& state, Output<Pose>& estimate, double t,
                         const Pose& T) {
  EstimatedState e;
  e.t = t;
  e.p_world = T.translation();
  e.q_world_body = Eigen::Quaterniond(T.linear());
  e.imu_lost = true;
  state.publish(t, e);
  estimate.publish(t, T);
}

// An estimated state's pose, T_world_body.
Pose pose_of(const EstimatedState& e) {
  Pose T = Pose::Identity();
  T.linear() = e.q_world_body.toRotationMatrix();
  T.translation() = e.p_world;
  return T;
}

// The filter's state on both outputs: the state stamped with the fix it
// rests on, the pose at the state's own time.
void publish_state(Output<EstimatedState>& state, Output<Pose>& estimate, double fix_stamp,
                   const EstimatedState& e) {
  state.publish(fix_stamp, e);
  estimate.publish(e.t, pose_of(e));
}

}  // namespace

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

EstimatorNode::EstimatorNode(std::string name, NodeOptions options, PoseImuFilterOptions filter,
                             double imu_timeout_s)
    : Node(std::move(name), options), filter_(filter), imu_timeout_s_(imu_timeout_s) {}

void EstimatorNode::step(StepContext& ctx) {
  const double now = ctx.clock.now();
  const bool imu_lost = last_imu_ >= 0 && now - last_imu_ > imu_timeout_s_;
  // Fixes first (they are older than the IMU samples that woke us), then
  // the IMU in order. Without the IMU the fixes go on as vision-only poses.
  while (auto p = pose.take()) {
    if (imu_lost) {
      publish_vision_only(state, estimate, p->stamp, p->value);
      continue;
    }
    filter_.correct(p->stamp, p->value);
    fix_stamp_ = p->stamp;
    has_fix_ = true;
  }
  bool any = false;
  while (auto m = imu.take()) {
    filter_.predict(m->value);
    any = true;
    last_imu_ = now;
  }
  if (!any || !has_fix_) return;
  publish_state(state, estimate, fix_stamp_, filter_.state());
}

EvoEkfNode::EvoEkfNode(std::string name, NodeOptions options, EvoEkfOptions filter,
                       const Eigen::Vector3d& start_position, double start_yaw,
                       double imu_timeout_s)
    : Node(std::move(name), options),
      filter_(std::move(filter), start_position, start_yaw),
      imu_timeout_s_(imu_timeout_s) {}

void EvoEkfNode::step(StepContext& ctx) {
  const double now = ctx.clock.now();
  // Read on every step, whatever follows: a reactive node that leaves a
  // message queued keeps a lockstep clock from advancing (Graph::idle).
  const bool told_landed = landed.take_latest().has_value();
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
    last_imu_ = now;
  }
  if (filter_.ready() && last_imu_ >= 0 && now - last_imu_ > imu_timeout_s_) {
    // The IMU is lost: EVO's motions chained at the last scale, as
    // vision-only poses for the controller's observer.
    while (auto m = evo.take())
      if (auto T = filter_.chain_vision(m->value))
        publish_vision_only(state, estimate, m->value.t, *T);
    return;
  }
  if (told_landed && !landed_ && filter_.ready()) {
    landed_ = true;
    held_ = filter_.state();
    held_.v_world.setZero();
    held_.w_body.setZero();
  }
  if (landed_) {
    // Down, motors off: the robot stands on the floor, so the estimate is
    // held there at zero velocity (what nothing flies on any more) instead
    // of integrating the floor's stop against EVO's view of the skid.
    while (evo.take()) ++after_landing_;
    if (!any) return;
    held_.t = filter_.state().t;
    publish_state(state, estimate, filter_.vision_stamp(), held_);
    return;
  }
  bool vision = false;
  while (auto m = evo.take()) {
    vision = true;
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
  // A fused frame goes out at once (the filter replays the buffered IMU up
  // to its newest sample), not with the next IMU sample: that waited up to
  // one IMU period (5 ms at 200 Hz) of the exposure -> motor latency.
  if ((!any && !vision) || !filter_.ready()) return;
  publish_state(state, estimate, filter_.vision_stamp(), filter_.state());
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

namespace {
ImuLossObserverOptions observer_for(const QuadControllerOptions& c) {
  ImuLossObserverOptions o;
  o.mass = c.mass;
  o.inertia = c.inertia;
  return o;
}
}  // namespace

ControllerNode::ControllerNode(std::string name, NodeOptions options,
                               QuadControllerOptions controller,
                               std::shared_ptr<const sim::FlightTrajectory> path,
                               FlightSupervisorOptions supervisor, double imu_timeout_s,
                               LandDetectorOptions land)
    : Node(std::move(name), options),
      controller_(controller),
      supervisor_(supervisor),
      land_(*path, land),
      observer_(observer_for(controller)),
      imu_timeout_s_(imu_timeout_s),
      vision_timeout_s_(supervisor.fix_timeout_s),
      path_(std::move(path)) {
  require(imu_timeout_s_ > 0, "quad_controller: imu_timeout_s must be > 0");
}

void ControllerNode::start_observer(double now) {
  // From the last estimate with the IMU, through the commands sent since.
  const EstimatedState& last = latest_->value;
  std::size_t first = 0;  // oldest sent command at or after last.t (ring index from the oldest)
  while (first < sent_size_ &&
         sent_[(sent_head_ + sent_.size() - sent_size_ + first) % sent_.size()].t < last.t)
    ++first;
  auto sent = [&](std::size_t k) -> const Sent& {
    return sent_[(sent_head_ + sent_.size() - sent_size_ + k) % sent_.size()];
  };
  const ControlOutput applied =
      sent_size_ == 0 ? ControlOutput{} : sent(first > 0 ? first - 1 : 0).c;
  observer_.start(last, applied);
  ControlOutput held = applied;
  for (std::size_t k = first; k < sent_size_; ++k) {
    observer_.predict(held, sent(k).t);
    held = sent(k).c;
  }
  observer_.predict(held, now);
}

void ControllerNode::step(StepContext& ctx) {
  if (auto s = in.take_latest()) {
    if (s->value.imu_lost) {
      vision_ = std::move(s);
      vision_pending_ = true;
    } else if (!imu_lost_) {
      latest_ = std::move(s);
    }
  }
  if (!latest_) return;
  const double now = ctx.clock.now();
  if (start_ < 0) start_ = last_ = now;
  const double gap = now - last_;
  const double dt = std::clamp(gap, 1e-4, 0.05);
  last_ = now;
  // The estimate must be stale for imu_timeout_s of the controller's own
  // running: after this thread itself was held up (the whole process stalled,
  // as a loaded machine does), the IMU chain gets that long again to catch up.
  const double period = options().rate_hz > 0 ? 1.0 / options().rate_hz : 0.0025;
  if (gap > 4 * period) fresh_at_ = now;
  fresh_at_ = std::max(fresh_at_, latest_->value.t);
  if (!imu_lost_ && (vision_pending_ || now - fresh_at_ > imu_timeout_s_)) {
    imu_lost_ = true;
    const double age = now - latest_->value.t;
    start_observer(now);
    supervisor_.imu_lost(observer_.state(), now);
    ctx.report_fault("IMU lost (estimate " + fault_seconds(age) +
                     " s old): hovering on the motor model and vision poses, then landing");
  }
  const ControlOutput held =
      sent_size_ > 0 ? sent_[(sent_head_ + sent_.size() - 1) % sent_.size()].c : ControlOutput{};
  if (imu_lost_) {
    observer_.predict(held, now);
    if (vision_pending_) {
      const EstimatedState& v = vision_->value;
      observer_.correct(v.t, pose_of(v));
      vision_pending_ = false;
    }
  }
  const EstimatedState& estimate = imu_lost_ ? observer_.state() : latest_->value;
  const double fix_stamp = imu_lost_ && vision_ ? vision_->stamp : latest_->stamp;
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
  // Vision still corrects the observer: a pose within the supervisor's fix
  // timeout (the same freshness the mission flies on).
  const bool vision_fresh = imu_lost_ && vision_ && now - vision_->stamp <= vision_timeout_s_;
  // Down at the mission's end (not during a safe landing, which stops its
  // motors itself): motors off from then on.
  const bool was_landed = land_.landed();
  if (!supervisor_.landing() && land_.update(now - start_, estimate) && !was_landed) {
    landed.publish(now, now - start_);
    APLOOP_LOG(info, name() + ": touched down at mission time " + fault_seconds(now - start_) +
                         " s: motors off");
  }
  const ControlOutput c = land_.landed() ? ControlOutput{}
                                         : supervisor_.control(controller_, sp, estimate, fix_stamp,
                                                               now, dt, vision_fresh);
  if (supervisor_.landing() && !landing_reported_) {
    landing_reported_ = true;
    if (!imu_lost_)
      ctx.report_fault("no fresh pose for " + fault_seconds(now - fix_stamp) +
                       " s: landing where it is");
  }
  if (supervisor_.halted() && !halt_reported_) {
    halt_reported_ = true;
    ctx.report_fault("landed: motors off");
  }
  sent_[sent_head_] = Sent{now, c};
  sent_head_ = (sent_head_ + 1) % sent_.size();
  sent_size_ = std::min(sent_size_ + 1, sent_.size());
  out.publish(fix_stamp, c);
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
