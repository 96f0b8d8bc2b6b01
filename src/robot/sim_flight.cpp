#include "aploop/robot/sim_flight.hpp"

#include <cmath>
#include <deque>
#include <memory>
#include <random>

#include "aploop/camera/catalog.hpp"
#include "aploop/core/lie.hpp"
#include "aploop/core/stopwatch.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/robot/imu_decimator.hpp"
#include "aploop/robot/quad_mixer.hpp"
#include "aploop/sim/renderer.hpp"
#include "aploop/vo/odometry.hpp"

namespace aploop::robot {

std::string SimFlightOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.in_range("physics_rate_hz", physics_rate_hz, 100.0, 100000.0);
  v.in_range("imu_rate_hz", imu_rate_hz, 1.0, physics_rate_hz);
  v.in_range("pose_rate_hz", pose_rate_hz, 0.1, physics_rate_hz);
  v.in_range("control_rate_hz", control_rate_hz, 1.0, physics_rate_hz);
  v.non_negative("pose_sigma_m", pose_sigma_m);
  v.non_negative("pose_sigma_rad", pose_sigma_rad);
  v.in_range("pose_latency_s", pose_latency_s, 0.0, 1.0);
  v.non_negative("settle_s", settle_s);
  v.check(!(pose_dropout_s < 0), "pose_dropout_s", pose_dropout_s, ">= 0");
  v.nested(supervisor.validate(v.child("supervisor")));
  v.nested(imu_noise.validate(v.child("imu_noise")));
  v.nested(vehicle.validate(v.child("vehicle")));
  v.nested(controller.validate(v.child("controller")));
  v.nested(filter.validate(v.child("filter")));
  v.nested(evo_ekf.validate(v.child("evo_ekf")));
  v.fail_if(renderer && !camera, "a renderer needs its camera");
  return v.message();
}

namespace {

// Due when the tick k of a rate falls in this physics step.
struct Ticker {
  double period, next = 0.0;
  bool due(double t) {
    if (t + 1e-12 < next) return false;
    next += period;
    return true;
  }
};

PathSetpoint setpoint(const sim::FlightTrajectory& path, double t) {
  const double tc = std::min(t, path.duration());
  PathSetpoint s;
  s.p_world = path.position(tc);
  s.v_world = t < path.duration() ? path.position(tc, 1) : Eigen::Vector3d::Zero();
  s.a_world = t < path.duration() ? path.position(tc, 2) : Eigen::Vector3d::Zero();
  s.yaw = path.yaw(tc);
  return s;
}

}  // namespace

SimFlightResult fly(const sim::FlightTrajectory& path, const SimFlightOptions& o) {
  require_valid(o.validate());
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  // Three draws in a fixed order. C++ leaves the evaluation order of
  // constructor arguments unspecified, and GCC drew Vector3d(n01(rng),
  // n01(rng), n01(rng)) last to first on x86-64 but first to last on
  // aarch64: the same seed gave the Pi another IMU bias and noise (the
  // landing test failed there, 1.11 m). z, y, x keeps x86-64's flights.
  auto gauss3 = [&](double sigma) -> Eigen::Vector3d {
    const double z = n01(rng), y = n01(rng), x = n01(rng);
    return Eigen::Vector3d(x, y, z) * sigma;  // a value, not an expression
  };

  // Start at rest at the path's start, rotors at hover speed (on the skids).
  sim::QuadrotorState start;
  start.p_world = path.position(0);
  start.q_world_body = Eigen::AngleAxisd(path.yaw(0), Eigen::Vector3d::UnitZ());
  start.rotor_speed.fill(
      std::sqrt(o.vehicle.mass * sim::kGravity / 4.0 / o.vehicle.thrust_coefficient));
  sim::Quadrotor vehicle(o.vehicle, start);
  QuadController controller(o.controller);
  FlightSupervisor supervisor(o.supervisor);
  double newest_fix_t = 0.0;
  const QuadMixer mixer({o.vehicle.arm, o.vehicle.thrust_coefficient, o.vehicle.drag_coefficient,
                         o.vehicle.max_rotor_speed, o.vehicle.battery.full_voltage()});
  EstimatedState initial;
  initial.t = 0;
  PoseImuFilter filter(o.filter, initial);
  // IMU errors: white noise at the sample rate (density * sqrt(rate)) and a
  // constant bias drawn once (the random walk is negligible over a flight).
  const double gyro_sigma = o.imu_noise.gyro_noise_density * std::sqrt(o.imu_rate_hz);
  const double accel_sigma = o.imu_noise.accel_noise_density * std::sqrt(o.imu_rate_hz);
  const Eigen::Vector3d gyro_bias = gauss3(o.imu_noise.gyro_bias_sigma);
  const Eigen::Vector3d accel_bias = gauss3(o.imu_noise.accel_bias_sigma);

  struct DelayedFix {
    double stamp, arrival;
    Eigen::Isometry3d pose;
  };
  std::vector<DelayedFix> fixes;
  // EVO mode: the odometry on rendered frames, its results delayed.
  std::unique_ptr<vo::Odometry> odometry;
  std::optional<EvoEkf> evo;
  if (o.renderer) {
    odometry = std::make_unique<vo::Odometry>(*o.camera->model, o.camera->T_body_cam,
                                              vo::OdometryOptions{});
    evo.emplace(o.evo_ekf, start.p_world, path.yaw(0));
  }
  struct DelayedVision {
    double arrival;
    EvoMeasurement m;
  };
  std::deque<DelayedVision> visions;
  std::size_t frame_index = 0;
  ImuDecimator imu_mean;
  Ticker imu_tick{1.0 / o.imu_rate_hz}, pose_tick{1.0 / o.pose_rate_hz},
      control_tick{1.0 / o.control_rate_hz};
  const double dt = 1.0 / o.physics_rate_hz, dt_control = 1.0 / o.control_rate_hz;
  const double end = path.duration() + o.settle_s;
  std::array<double, 4> throttle{};
  const double hover =
      std::sqrt(o.vehicle.mass * sim::kGravity / 4.0 / o.vehicle.thrust_coefficient) /
      o.vehicle.max_rotor_speed;
  throttle.fill(hover);

  SimFlightResult r;
  r.min_voltage = vehicle.state().voltage;
  double sq_track = 0, sq_est = 0;
  std::size_t n = 0;
  for (double t = 0; t <= end; t += dt) {
    const sim::QuadrotorState& s = vehicle.state();
    if (imu_tick.due(t)) {
      // The mean over the physics steps since the last reading
      // (imu_decimator.hpp: the floor's push at touch-down is kept).
      const auto [rate, force] = imu_mean.take({s.w_body, vehicle.specific_force_body()});
      ImuReading imu;
      imu.t = t;
      imu.gyro = rate + gyro_bias + gauss3(gyro_sigma);
      imu.accel = force + accel_bias + gauss3(accel_sigma);
      if (evo)
        evo->add_imu({imu.t, imu.gyro, imu.accel});
      else
        filter.predict(imu);
    }
    if (evo && pose_tick.due(t) && t < o.pose_dropout_s) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = s.q_world_body.toRotationMatrix();
      T.translation() = s.p_world;
      const vo::FrameResult fr =
          odometry->process(t, o.renderer->render(T, frame_index++, t).image);
      EvoMeasurement m;
      m.t = t;
      m.segment_start = fr.segment_start;
      m.tracking = fr.state == vo::TrackingState::tracking;
      m.skipped = fr.skipped;
      m.motion = fr.motion;
      visions.push_back({t + o.pose_latency_s, std::move(m)});
    }
    while (!visions.empty() && visions.front().arrival <= t + 1e-12) {
      (void)evo->add_vision(visions.front().m);
      newest_fix_t = evo->vision_stamp();
      visions.pop_front();
    }
    if (!evo && pose_tick.due(t) && t < o.pose_dropout_s) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() =
          (s.q_world_body * so3::exp_quaternion(gauss3(o.pose_sigma_rad))).toRotationMatrix();
      T.translation() = s.p_world + gauss3(o.pose_sigma_m);
      fixes.push_back({t, t + o.pose_latency_s, T});
    }
    // Fixes are applied when they arrive; a late fix still corrects (the
    // filter has no history to replay: the latency shows up as error).
    while (!fixes.empty() && fixes.front().arrival <= t + 1e-12) {
      filter.correct(fixes.front().stamp, fixes.front().pose);
      newest_fix_t = fixes.front().stamp;
      fixes.erase(fixes.begin());
    }
    // With EVO nothing flies before the EKF has started (at the first frame).
    if (control_tick.due(t) && (!evo || evo->ready())) {
      const Stopwatch watch;
      const PathSetpoint sp = setpoint(path, t);
      const EstimatedState estimate = evo ? evo->state() : filter.state();
      const ControlOutput c =
          supervisor.control(controller, sp, estimate, newest_fix_t, t, dt_control);
      const MixerOutput m = mixer.mix(c.thrust, c.torque, s.voltage);
      throttle = m.throttle;
      r.control_step_s.push_back(watch.elapsed_seconds());
      r.saturated_steps += m.saturated;
      // Records at the control rate.
      Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
      truth.linear() = s.q_world_body.toRotationMatrix();
      truth.translation() = s.p_world;
      Eigen::Isometry3d est = Eigen::Isometry3d::Identity();
      est.linear() = estimate.q_world_body.toRotationMatrix();
      est.translation() = estimate.p_world;
      Eigen::Isometry3d intended = Eigen::Isometry3d::Identity();
      intended.translation() = sp.p_world;
      intended.linear() = Eigen::AngleAxisd(sp.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      r.truth.stamps.push_back(t);
      r.truth.poses.push_back(truth);
      r.estimate.stamps.push_back(t);
      r.estimate.poses.push_back(est);
      r.intended.stamps.push_back(t);
      r.intended.poses.push_back(intended);
      const double e = (s.p_world - sp.p_world).norm();
      sq_track += e * e;
      r.tracking_max_m = std::max(r.tracking_max_m, e);
      sq_est += (s.p_world - estimate.p_world).squaredNorm();
      ++n;
    }
    vehicle.step(throttle, dt);
    imu_mean.add(vehicle.state().w_body, vehicle.specific_force_body());
    r.min_voltage = std::min(r.min_voltage, vehicle.state().voltage);
  }
  r.tracking_rmse_m = std::sqrt(sq_track / std::max<std::size_t>(1, n));
  r.estimate_rmse_m = std::sqrt(sq_est / std::max<std::size_t>(1, n));
  r.landing_error_m = (vehicle.state().p_world - start.p_world).norm();
  if (!r.estimate.empty())
    r.landing_estimate_error_m =
        (r.estimate.poses.back().translation() - vehicle.state().p_world).norm();
  if (evo) {
    r.evo = evo->counters();
    r.evo_scale = evo->scale();
  }
  r.landing_since = supervisor.landing_since();
  r.halted = supervisor.halted();
  return r;
}

}  // namespace aploop::robot
