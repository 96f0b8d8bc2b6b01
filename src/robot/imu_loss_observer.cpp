#include "aploop/robot/imu_loss_observer.hpp"

#include <algorithm>
#include <cmath>

#include "aploop/core/error.hpp"
#include "aploop/core/lie.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/sim/quadrotor.hpp"

namespace aploop::robot {

std::string ImuLossObserverOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.positive("mass", mass);
  v.check(inertia.allFinite() && (inertia.array() > 0).all(), "inertia", inertia.norm(), "> 0");
  v.positive("motor_time_constant", motor_time_constant);
  v.non_negative("linear_drag", linear_drag);
  v.in_range("attitude_gain", attitude_gain, 0.0, 1.0);
  v.non_negative("rate_gain", rate_gain);
  v.in_range("position_gain", position_gain, 0.0, 1.0);
  v.non_negative("velocity_gain", velocity_gain);
  v.positive("history_s", history_s);
  return v.message();
}

ImuLossObserver::ImuLossObserver(ImuLossObserverOptions options) : options_(std::move(options)) {
  require_valid(options_.validate());
  // 1 kHz at most (predict's substeps) over the history.
  history_.resize(static_cast<std::size_t>(std::ceil(options_.history_s * 1000.0)) + 1);
}

void ImuLossObserver::start(const EstimatedState& last, const ControlOutput& applied) {
  x_ = last;
  x_.imu_lost = false;
  thrust_ = applied.thrust;
  torque_ = applied.torque;
  head_ = size_ = 0;
  started_ = true;
  remember();
}

void ImuLossObserver::remember() {
  history_[head_] = Past{x_.t, x_.q_world_body, x_.p_world};
  head_ = (head_ + 1) % history_.size();
  size_ = std::min(size_ + 1, history_.size());
}

void ImuLossObserver::predict(const ControlOutput& command, double t) {
  APLOOP_CHECK(started_);
  const Eigen::Vector3d& J = options_.inertia;
  // Euler substeps of at most 1 ms: the rotor lag (30 ms) is the fastest
  // dynamics, so this is accurate to a fraction of a per cent.
  while (x_.t < t) {
    const double dt = std::min(1e-3, t - x_.t);
    const double a = dt / options_.motor_time_constant;
    thrust_ += std::min(1.0, a) * (command.thrust - thrust_);
    torque_ += std::min(1.0, a) * (command.torque - torque_);
    const Eigen::Vector3d Jw = J.cwiseProduct(x_.w_body);
    x_.w_body += dt * (torque_ - x_.w_body.cross(Jw)).cwiseQuotient(J);
    x_.q_world_body = (x_.q_world_body * so3::exp_quaternion(x_.w_body * dt)).normalized();
    const Eigen::Vector3d accel = x_.q_world_body * Eigen::Vector3d(0, 0, thrust_ / options_.mass) -
                                  Eigen::Vector3d(0, 0, sim::kGravity) -
                                  options_.linear_drag / options_.mass * x_.v_world;
    x_.p_world += dt * x_.v_world + 0.5 * dt * dt * accel;
    x_.v_world += dt * accel;
    x_.t += dt;
    remember();
  }
}

bool ImuLossObserver::correct(double t, const Eigen::Isometry3d& T_world_body) {
  APLOOP_CHECK(started_);
  // The predicted state nearest the exposure time.
  const Past* past = nullptr;
  for (std::size_t k = 0; k < size_; ++k) {
    const Past& p = history_[(head_ + history_.size() - 1 - k) % history_.size()];
    if (!past || std::abs(p.t - t) < std::abs(past->t - t)) past = &p;
    if (p.t <= t) break;
  }
  if (!past || std::abs(past->t - t) > 2e-3) return false;  // older than the history
  const Eigen::Quaterniond q_meas(T_world_body.linear());
  const Eigen::Vector3d e_att = so3::log(past->q.conjugate() * q_meas);  // body frame
  const Eigen::Vector3d e_pos = T_world_body.translation() - past->p;
  const Eigen::Quaterniond dq = so3::exp_quaternion(options_.attitude_gain * e_att);
  x_.q_world_body = (x_.q_world_body * dq).normalized();
  x_.w_body += options_.rate_gain * e_att;
  x_.p_world += options_.position_gain * e_pos;
  x_.v_world += options_.velocity_gain * e_pos;
  // The history moves with the state, so the next pose is not corrected
  // for the same error twice.
  for (std::size_t k = 0; k < size_; ++k) {
    Past& p = history_[(head_ + history_.size() - 1 - k) % history_.size()];
    if (p.t < past->t) break;
    p.q = (p.q * dq).normalized();
    p.p += options_.position_gain * e_pos;
  }
  ++corrections_;
  return true;
}

}  // namespace aploop::robot
