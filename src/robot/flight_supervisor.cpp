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
  const Eigen::Vector3d x = est.q_world_body * Eigen::Vector3d::UnitX();
  yaw_ = std::atan2(x.y(), x.x());
  halt_at_ = hover_until_ + std::max(0.0, est.p_world.z()) / options_.descent_speed +
             options_.halt_margin_s;
}

void FlightSupervisor::imu_lost(const EstimatedState& est, double now) {
  if (!landing_start_) start_landing(est, now, options_.imu_loss_hover_s);
}

ControlOutput FlightSupervisor::control(QuadController& controller, const PathSetpoint& planned,
                                        const EstimatedState& est, double newest_fix_t, double now,
                                        double dt) {
  if (!landing_start_ && now - newest_fix_t <= options_.fix_timeout_s)
    return controller.update(planned, est, dt);
  if (!landing_start_) start_landing(est, now, 0.0);
  if (now >= halt_at_) halted_ = true;
  if (halted_) return ControlOutput{};  // zero thrust, zero torque: motors off
  const double vz = now < hover_until_ ? 0.0 : -options_.descent_speed;
  return controller.update_level(vz, yaw_, est, dt);
}

}  // namespace aploop::robot
