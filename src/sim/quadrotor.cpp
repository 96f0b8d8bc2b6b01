#include "aploop/sim/quadrotor.hpp"

#include <algorithm>
#include <cmath>

#include "aploop/core/error.hpp"
#include "aploop/core/lie.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/sim/flight_trajectory.hpp"

namespace aploop::sim {

std::string QuadrotorParams::validate(std::string_view owner) const {
  Validator v(owner);
  v.positive("mass", mass);
  v.check(inertia.allFinite() && inertia.minCoeff() > 0, "inertia", inertia.minCoeff(), "> 0");
  v.positive("arm", arm);
  v.positive("thrust_coefficient", thrust_coefficient);
  v.non_negative("drag_coefficient", drag_coefficient);
  v.positive("max_rotor_speed", max_rotor_speed);
  v.positive("motor_time_constant", motor_time_constant);
  v.non_negative("linear_drag", linear_drag);
  v.in_range("efficiency", efficiency, 0.05, 1.0);
  v.non_negative("avionics_current_a", avionics_current_a);
  v.nested(battery.validate(v.child("battery")));
  return v.message();
}

double QuadrotorParams::max_rotor_thrust() const {
  return thrust_coefficient * max_rotor_speed * max_rotor_speed;
}

std::array<Eigen::Vector2d, 4> Quadrotor::rotor_positions(double arm) {
  const double a = arm / std::sqrt(2.0);
  return {Eigen::Vector2d(a, a), Eigen::Vector2d(a, -a), Eigen::Vector2d(-a, -a),
          Eigen::Vector2d(-a, a)};
}

Quadrotor::Quadrotor(QuadrotorParams params, QuadrotorState initial)
    : params_(std::move(params)), state_(std::move(initial)) {
  require_valid(params_.validate());
  state_.voltage = params_.battery.voltage(state_.charge, 0.0);
}

Eigen::Vector3d Quadrotor::specific_force_body() const {
  return state_.q_world_body.conjugate() * (state_.a_world + Eigen::Vector3d(0, 0, kGravity));
}

void Quadrotor::step(const std::array<double, 4>& throttle, double dt) {
  APLOOP_CHECK(dt > 0 && dt <= 0.01, "Quadrotor::step: dt in (0, 10 ms]");
  QuadrotorState& s = state_;
  const QuadrotorParams& P = params_;
  // ESC: the rotor speed target scales with the pack voltage (battery sag
  // lowers what full throttle achieves); the motor follows with a lag.
  const double v_ratio = std::max(0.0, s.voltage) / P.battery.full_voltage();
  const double lag = 1.0 - std::exp(-dt / P.motor_time_constant);
  const auto rotors = rotor_positions(P.arm);
  double thrust = 0, shaft_power = 0;
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) {
    const double u = std::clamp(throttle[i], 0.0, 1.0);
    const double target = u * P.max_rotor_speed * v_ratio;
    s.rotor_speed[i] += lag * (target - s.rotor_speed[i]);
    const double w2 = s.rotor_speed[i] * s.rotor_speed[i];
    const double ti = P.thrust_coefficient * w2;
    thrust += ti;
    torque.x() += rotors[i].y() * ti;
    torque.y() -= rotors[i].x() * ti;
    torque.z() -= spin(i) * P.drag_coefficient * w2;
    shaft_power += P.drag_coefficient * w2 * s.rotor_speed[i];
  }
  // Battery: current from the electrical power at the present voltage.
  const double v_open = P.battery.voltage(s.charge, 0.0);
  s.current = P.avionics_current_a + shaft_power / P.efficiency / std::max(1.0, v_open);
  s.voltage = P.battery.voltage(s.charge, s.current);
  s.charge = std::max(0.0, s.charge - s.current * dt / (3600.0 * P.battery.capacity_ah));

  // Translation (semi-implicit Euler): thrust along body z, gravity, drag.
  const Eigen::Matrix3d R = s.q_world_body.toRotationMatrix();
  Eigen::Vector3d a = R.col(2) * thrust / P.mass - Eigen::Vector3d(0, 0, kGravity) -
                      P.linear_drag / P.mass * s.v_world;
  // The floor: it pushes back as hard as needed, and holds the robot still
  // while the thrust does not lift it.
  const Eigen::Vector3d v_before = s.v_world;
  const bool on_ground = s.p_world.z() <= 0.0 && a.z() <= 0.0;
  if (on_ground) {
    a.setZero();
    s.v_world.setZero();
  }
  s.v_world += a * dt;
  s.p_world += s.v_world * dt;
  if (s.p_world.z() < 0.0) {
    s.p_world.z() = 0.0;
    s.v_world.z() = std::max(0.0, s.v_world.z());
  }
  // What the IMU feels is the velocity's whole change over the step, the
  // floor's push included. The free acceleration alone left out the stop at
  // touch-down, so an estimator integrating the IMU went on descending
  // through the floor while the camera saw the robot stand (issue 12).
  s.a_world = (s.v_world - v_before) / dt;
  // Rotation: Euler's equations, then the attitude along the body rate.
  const Eigen::Vector3d J = P.inertia;
  const Eigen::Vector3d Jw = J.cwiseProduct(s.w_body);
  if (on_ground) {
    s.w_body.setZero();
  } else {
    s.w_body += (torque - s.w_body.cross(Jw)).cwiseQuotient(J) * dt;
  }
  s.q_world_body = (s.q_world_body * so3::exp_quaternion(s.w_body * dt)).normalized();
  s.t += dt;
}

}  // namespace aploop::sim
