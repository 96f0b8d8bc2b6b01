#include "aploop/robot/sim_vehicle.hpp"

#include <cmath>

#include "aploop/core/lie.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::robot {

std::string SimVehicleOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.in_range("physics_rate_hz", physics_rate_hz, 100.0, 100000.0);
  v.in_range("imu_rate_hz", imu_rate_hz, 1.0, physics_rate_hz);
  v.non_negative("pose_sigma_m", pose_sigma_m);
  v.non_negative("pose_sigma_rad", pose_sigma_rad);
  v.nested(imu_noise.validate(v.child("imu_noise")));
  v.nested(vehicle.validate(v.child("vehicle")));
  return v.message();
}

class SimVehicle::VehicleImu final : public Imu {
 public:
  explicit VehicleImu(std::shared_ptr<SimVehicle> v) : v_(std::move(v)) {}
  std::vector<ImuReading> read() override {
    std::lock_guard lock(v_->mutex_);
    std::vector<ImuReading> out(v_->imu_queue_.begin(), v_->imu_queue_.end());
    v_->imu_queue_.clear();
    return out;
  }
  [[nodiscard]] double rate_hz() const override { return v_->options_.imu_rate_hz; }
  [[nodiscard]] std::string describe() const override { return "simulated quadrotor IMU"; }

 private:
  std::shared_ptr<SimVehicle> v_;
};

class SimVehicle::VehicleMotors final : public Motors {
 public:
  explicit VehicleMotors(std::shared_ptr<SimVehicle> v) : v_(std::move(v)) {}
  [[nodiscard]] std::size_t count() const override { return 4; }
  void command(std::span<const double> throttle) override {
    check_throttle(throttle, 4, describe());
    std::lock_guard lock(v_->mutex_);
    std::copy(throttle.begin(), throttle.end(), v_->throttle_.begin());
  }
  void stop() override {
    std::lock_guard lock(v_->mutex_);
    v_->throttle_.fill(0.0);
  }
  [[nodiscard]] std::string describe() const override { return "simulated quadrotor ESCs"; }

 private:
  std::shared_ptr<SimVehicle> v_;
};

class SimVehicle::VehicleBattery final : public Battery {
 public:
  explicit VehicleBattery(std::shared_ptr<SimVehicle> v) : v_(std::move(v)) {}
  BatteryReading read() override {
    std::lock_guard lock(v_->mutex_);
    const auto& s = v_->quad_.state();
    return {s.t, s.voltage, s.current, s.charge};
  }
  [[nodiscard]] std::string describe() const override { return "simulated quadrotor battery"; }

 private:
  std::shared_ptr<SimVehicle> v_;
};

SimVehicle::SimVehicle(SimVehicleOptions options, const Eigen::Isometry3d& start)
    : options_(std::move(options)),
      quad_([&] {
        require_valid(options_.validate());
        sim::QuadrotorState s;
        s.p_world = start.translation();
        s.q_world_body = Eigen::Quaterniond(start.linear());
        s.rotor_speed.fill(std::sqrt(options_.vehicle.mass * sim::kGravity / 4.0 /
                                     options_.vehicle.thrust_coefficient));
        return sim::Quadrotor(options_.vehicle, s);
      }()),
      rng_(options_.seed) {
  // Hover throttle until the first command: the vehicle starts on its skids
  // with the rotors spinning, as the closed-loop reference does.
  throttle_.fill(quad_.state().rotor_speed[0] / options_.vehicle.max_rotor_speed);
  gyro_bias_ = gauss3(options_.imu_noise.gyro_bias_sigma);
  accel_bias_ = gauss3(options_.imu_noise.accel_bias_sigma);
}

Eigen::Vector3d SimVehicle::gauss3(double sigma) {
  // Named draws, z first: the order of constructor arguments is unspecified
  // and this is x86-64 GCC's (docs/development.md, "Raspberry Pi"), so one
  // seed gives the same noise on a Pi (as robot::fly's gauss3).
  const double z = n01_(rng_), y = n01_(rng_), x = n01_(rng_);
  return Eigen::Vector3d(x, y, z) * sigma;
}

void SimVehicle::advance_to(double t) {
  std::lock_guard lock(mutex_);
  if (!started_) {
    sim::QuadrotorState s = quad_.state();
    s.t = t;
    quad_ = sim::Quadrotor(options_.vehicle, s);
    next_imu_t_ = t;
    started_ = true;
    return;
  }
  const double dt = 1.0 / options_.physics_rate_hz;
  const double gyro_sigma = options_.imu_noise.gyro_noise_density * std::sqrt(options_.imu_rate_hz);
  const double accel_sigma =
      options_.imu_noise.accel_noise_density * std::sqrt(options_.imu_rate_hz);
  while (quad_.state().t + dt <= t + 1e-12) {
    quad_.step(throttle_, dt);
    // The reading is the mean over the physics steps since the last one
    // (imu_decimator.hpp: the floor's push at touch-down is kept).
    imu_mean_.add(quad_.state().w_body, quad_.specific_force_body());
    const double now = quad_.state().t;
    if (now + 1e-12 >= next_imu_t_) {
      next_imu_t_ += 1.0 / options_.imu_rate_hz;
      const auto [rate, force] =
          imu_mean_.take({quad_.state().w_body, quad_.specific_force_body()});
      ImuReading r;
      r.t = now;
      r.gyro = rate + gyro_bias_ + gauss3(gyro_sigma);
      r.accel = force + accel_bias_ + gauss3(accel_sigma);
      r.temperature_c = 25.0;
      imu_queue_.push_back(r);
      if (imu_queue_.size() > 10000) imu_queue_.pop_front();  // nobody reads: bounded
    }
  }
}

std::pair<double, Eigen::Isometry3d> SimVehicle::pose_fix() {
  std::lock_guard lock(mutex_);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (quad_.state().q_world_body * so3::exp_quaternion(gauss3(options_.pose_sigma_rad)))
                   .toRotationMatrix();
  T.translation() = quad_.state().p_world + gauss3(options_.pose_sigma_m);
  return {quad_.state().t, T};
}

Eigen::Isometry3d SimVehicle::true_pose() const {
  std::lock_guard lock(mutex_);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = quad_.state().q_world_body.toRotationMatrix();
  T.translation() = quad_.state().p_world;
  return T;
}

double SimVehicle::time() const {
  std::lock_guard lock(mutex_);
  return quad_.state().t;
}

std::array<double, 4> SimVehicle::throttle() const {
  std::lock_guard lock(mutex_);
  return throttle_;
}

double SimVehicle::voltage() const {
  std::lock_guard lock(mutex_);
  return quad_.state().voltage;
}

std::shared_ptr<Imu> SimVehicle::imu() { return std::make_shared<VehicleImu>(shared_from_this()); }

std::shared_ptr<Battery> SimVehicle::battery() {
  return std::make_shared<VehicleBattery>(shared_from_this());
}

std::shared_ptr<Motors> SimVehicle::motors() {
  return std::make_shared<VehicleMotors>(shared_from_this());
}

}  // namespace aploop::robot
