#include "aploop/robot/flight_supervisor.hpp"

#include <cmath>

#include "aploop/core/validate.hpp"

namespace aploop::robot {

std::string FlightSupervisorOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.positive("fix_timeout_s", fix_timeout_s);
  v.in_range("descent_speed", descent_speed, 0.05, 3.0);
  v.non_negative("halt_margin_s", halt_margin_s);
  v.non_negative("imu_loss_hover_s", imu_loss_hover_s);
  return v.message();
}

FlightSupervisor::FlightSupervisor(FlightSupervisorOptions options) : options_(options) {
  require_valid(options_.validate());
}

void FlightSupervisor::start_landing(const EstimatedState& est, double now, double hover_s) {
  landing_start_ = now;
  hover_until_ = now + hover_s;
  hold_ = est.p_world;
  const Eigen::Vector3d x = est.q_world_body * Eigen::Vector3d::UnitX();
  yaw_ = std::atan2(x.y(), x.x());
  halt_at_ = hover_until_ + std::max(0.0, est.p_world.z()) / options_.descent_speed +
             options_.halt_margin_s;
}

void FlightSupervisor::imu_lost(const EstimatedState& est, double now) {
  imu_lost_ = true;
  if (!landing_start_) start_landing(est, now, options_.imu_loss_hover_s);
}

ControlOutput FlightSupervisor::control(QuadController& controller, const PathSetpoint& planned,
                                        const EstimatedState& est, double newest_fix_t, double now,
                                        double dt, bool vision_fresh) {
  if (!landing_start_ && now - newest_fix_t <= options_.fix_timeout_s)
    return controller.update(planned, est, dt);
  if (!landing_start_) start_landing(est, now, 0.0);
  if (now >= halt_at_) halted_ = true;
  if (halted_) return ControlOutput{};  // zero thrust, zero torque: motors off
  const double vz = now < hover_until_ ? 0.0 : -options_.descent_speed;
  if (imu_lost_ && vision_fresh) {
    // Hold the position where the landing started, descending on a ramp.
    PathSetpoint hold;
    hold.p_world = hold_;
    hold.p_world.z() =
        std::max(0.0, hold_.z() - options_.descent_speed * std::max(0.0, now - hover_until_));
    hold.v_world.z() = hold.p_world.z() > 0 ? vz : 0.0;
    hold.yaw = yaw_;
    return controller.update(hold, est, dt);
  }
  return controller.update_level(vz, yaw_, est, dt);
}

}  // namespace aploop::robot
