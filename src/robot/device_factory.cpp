#include "device_factory.hpp"

#include <functional>
#include <limits>
#include <map>

#include "aploop/camera/calibration_io.hpp"
#include "aploop/camera/catalog.hpp"
#include "aploop/core/error.hpp"
#include "aploop/robot/imu_fault.hpp"
#include "aploop/robot/ina219.hpp"
#include "aploop/robot/linux_gpio.hpp"
#include "aploop/robot/linux_i2c_bus.hpp"
#include "aploop/robot/mpu6050.hpp"
#include "aploop/robot/sim_camera.hpp"
#include "aploop/robot/sim_imu.hpp"
#include "aploop/robot/sim_motors.hpp"
#include "aploop/sim/renderer.hpp"

namespace aploop::robot {
namespace {

struct Ctx {
  ComponentSpec& spec;
  const RobotDescription& description;
  const BuildOptions& options;
  DeviceSet& devices;
  SharedBuses& buses;
  DeviceHandle& handle;
  Params& p() { return spec.params; }
};

// Buses are shared between devices on the same adapter (flypi: the IMU and
// the PWM board on /dev/i2c-1).
std::shared_ptr<I2cBus> open_bus(Ctx& c, const std::string& path) {
  auto& bus = c.buses[path];
  if (!bus) bus = std::make_shared<LinuxI2cBus>(path);
  return bus;
}

// A GPIO line offset (required).
int line_offset(Ctx& c, std::string_view key) {
  const int offset = c.p().integer(key, -1);
  if (offset < 0) c.p().problem(key, "missing (a GPIO line offset)");
  return offset;
}

// Records an options' validate() message as a problem; true when valid.
bool valid(Ctx& c, const std::string& message) {
  if (!message.empty()) c.p().problem("", message);
  return message.empty();
}

// A sim device without --sim is a device failure, not a file problem: the
// file is fine, the run lacks a world.
const SimWorld& world(Ctx& c) {
  if (!c.options.world) throw Error("a simulated device: run with --sim WORLD");
  return *c.options.world;
}

void mpu6050(Ctx& c) {
  const std::string bus_path = c.p().text("bus", "/dev/i2c-1");
  Mpu6050Options o;
  o.address = static_cast<std::uint8_t>(c.p().integer("address", o.address));
  o.dlpf = c.p().integer("dlpf", o.dlpf);
  o.sample_rate_divider = c.p().integer("sample_rate_divider", o.sample_rate_divider);
  o.gyro_range_dps = c.p().number("gyro_range_dps", o.gyro_range_dps);
  o.accel_range_g = c.p().number("accel_range_g", o.accel_range_g);
  const bool self_test = c.p().boolean("self_test", false);
  if (!valid(c, o.validate("devices." + c.spec.name))) return;
  c.p().report_unread();
  auto bus = open_bus(c, bus_path);
  c.handle.owned.push_back(bus);
  auto imu = std::make_shared<Mpu6050>(*bus, *c.options.clock, o);
  c.handle.description = imu->describe();
  imu->initialise();
  c.handle.description = imu->describe();
  if (self_test && !imu->self_test().passed()) throw Error(imu->describe() + ": self-test failed");
  c.handle.imu = imu;
}

void pca9685(Ctx& c) {
  const std::string bus_path = c.p().text("bus", "/dev/i2c-1");
  Pca9685Options o;
  o.address = static_cast<std::uint8_t>(c.p().integer("address", o.address));
  o.frequency_hz = c.p().number("frequency_hz", o.frequency_hz);
  o.oscillator_hz = c.p().number("oscillator_hz", o.oscillator_hz);
  if (!valid(c, o.validate("devices." + c.spec.name))) return;
  c.p().report_unread();
  auto bus = open_bus(c, bus_path);
  c.handle.owned.push_back(bus);
  auto pwm = std::make_shared<Pca9685>(*bus, o);
  c.handle.description = pwm->describe();
  pwm->initialise();
  c.handle.pwm = pwm;
}

void ina219(Ctx& c) {
  const std::string bus_path = c.p().text("bus", "/dev/i2c-1");
  Ina219Options o;
  o.address = static_cast<std::uint8_t>(c.p().integer("address", o.address));
  o.shunt_ohm = c.p().number("shunt_ohm", o.shunt_ohm);
  o.pack.cells = c.p().integer("cells", o.pack.cells);
  if (!valid(c, o.validate("devices." + c.spec.name))) return;
  c.p().report_unread();
  auto bus = open_bus(c, bus_path);
  c.handle.owned.push_back(bus);
  auto monitor = std::make_shared<Ina219>(*bus, *c.options.clock, o);
  c.handle.description = monitor->describe();
  monitor->initialise();
  c.handle.battery = monitor;
}

void esc(Ctx& c) {
  EscOptions o;
  const std::string pwm_name = c.p().required_text("pwm");
  o.channels = c.p().integers("channels", {});
  o.min_pulse_us = c.p().number("min_pulse_us", o.min_pulse_us);
  o.max_pulse_us = c.p().number("max_pulse_us", o.max_pulse_us);
  o.reversible = c.p().boolean("reversible", o.reversible);
  const DeviceHandle* pwm = c.devices.find(pwm_name);
  if (!pwm_name.empty() && (!pwm || pwm->type != "pca9685")) {
    c.p().problem("pwm", "'" + pwm_name + "' is not a pca9685 device declared before");
    return;
  }
  if (!valid(c, o.validate("devices." + c.spec.name))) return;
  c.p().report_unread();
  if (!pwm || !pwm->ok) throw Error("its PWM board '" + pwm_name + "' failed");
  auto motors = std::make_shared<EscMotors>(*pwm->pwm, o);
  c.handle.owned.push_back(pwm->pwm);
  c.handle.description = motors->describe();
  motors->stop();  // arm at zero thrust
  c.handle.motors = motors;
}

void hc_sr04(Ctx& c) {
  HcSr04Options o;
  const std::string chip = c.p().text("chip", "gpiochip0");
  const int trigger = line_offset(c, "trigger");
  const int echo = line_offset(c, "echo");
  o.speed_of_sound = c.p().number("speed_of_sound", o.speed_of_sound);
  const bool ok = valid(c, o.validate("devices." + c.spec.name));
  c.p().report_unread();
  if (trigger < 0 || echo < 0 || !ok) return;
  c.handle.description = "HC-SR04 on " + chip;
  std::shared_ptr<GpioOutput> t = open_gpio_output(chip, static_cast<unsigned>(trigger));
  std::shared_ptr<GpioInput> e = open_gpio_input(chip, static_cast<unsigned>(echo));
  auto sonar = std::make_shared<HcSr04>(*t, *e, o);
  c.handle.owned = {t, e};
  c.handle.description = sonar->describe();
  sonar->measure();  // the probe: a missing module throws
  c.handle.sonar = sonar;
}

void encoder(Ctx& c) {
  WheelEncoderOptions o;
  const std::string chip = c.p().text("chip", "gpiochip0");
  const int a = line_offset(c, "a");
  const int b = line_offset(c, "b");
  o.counts_per_revolution = c.p().integer("counts_per_revolution", o.counts_per_revolution);
  o.wheel_radius_m = c.p().number("wheel_radius_m", o.wheel_radius_m);
  o.reversed = c.p().boolean("reversed", o.reversed);
  const bool ok = valid(c, o.validate("devices." + c.spec.name));
  c.p().report_unread();
  if (a < 0 || b < 0 || !ok) return;
  c.handle.description = "quadrature encoder on " + chip;
  std::shared_ptr<GpioInput> la = open_gpio_input(chip, static_cast<unsigned>(a));
  std::shared_ptr<GpioInput> lb = open_gpio_input(chip, static_cast<unsigned>(b));
  c.handle.owned = {la, lb};
  c.handle.encoder = std::make_shared<WheelEncoder>(*la, *lb, o);
}

// The camera model of a camera device: its calibration (required).
std::shared_ptr<camera::MountedCamera> calibration_of(Ctx& c) {
  const std::string name = c.p().required_text("calibration");
  if (name.empty()) return nullptr;
  const CalibrationSpec* cal = c.description.calibration(name);
  if (!cal) {
    c.p().problem("calibration", "'" + name + "' is not in calibrations");
    return nullptr;
  }
  auto m = std::make_shared<camera::MountedCamera>();
  m->name = name;
  try {
    m->model = camera::load_camera(cal->file);
  } catch (const Error& e) {
    c.spec.params.problem("calibration", e.what());
    return nullptr;
  }
  return m;
}

void v4l2_camera(Ctx& c) {
  const std::string source = c.p().text("device", c.p().text("file", ""));
  if (source.empty())
    c.p().problem("device", "missing (/dev/video0, a camera index or a video file)");
  auto model = calibration_of(c);
  c.p().report_unread();
  if (source.empty() || !model) return;
  c.handle.description = "camera " + source;
  c.handle.camera = std::make_shared<vo::VideoCaptureSource>(source);
  c.handle.description = c.handle.camera->describe();
  c.handle.camera_model = model;
}

void image_folder_camera(Ctx& c) {
  const std::string folder = c.p().required_text("folder");
  vo::ImageFolderOptions o;
  if (c.p().has("rate_hz")) o.rate_hz = c.p().number("rate_hz", 30.0);
  auto model = calibration_of(c);
  c.p().report_unread();
  if (folder.empty() || !model) return;
  std::filesystem::path dir = folder;
  if (dir.is_relative()) dir = c.description.file.parent_path() / dir;
  c.handle.description = "image folder " + dir.string();
  c.handle.camera = std::make_shared<vo::ImageFolderSource>(dir, o);
  c.handle.description = c.handle.camera->describe();
  c.handle.camera_model = model;
}

// Injected IMU faults (simulation only): `<prefix>nan_after_s`, `<prefix>stop_after_s`.
ImuFaultOptions imu_faults(Ctx& c, const std::string& prefix) {
  ImuFaultOptions f;
  f.nan_after_s = c.p().number(prefix + "nan_after_s", f.nan_after_s);
  f.stop_after_s = c.p().number(prefix + "stop_after_s", f.stop_after_s);
  if (const std::string m = f.validate("devices." + c.spec.name); !m.empty()) c.p().problem("", m);
  return f;
}

std::shared_ptr<Imu> with_faults(std::shared_ptr<Imu> imu, const ImuFaultOptions& f) {
  if (!f.any()) return imu;
  return std::make_shared<FaultyImu>(std::move(imu), f);
}

void sim_imu(Ctx& c) {
  const double rate = c.p().number("rate_hz", 200.0);
  const bool noise = c.p().boolean("noise", true);
  const int seed = c.p().integer("seed", 1);
  const ImuFaultOptions faults = imu_faults(c, "");
  if (!(rate > 0 && rate <= 10000)) c.p().problem("rate_hz", "must be in (0, 10000]");
  c.p().report_unread();
  const SimWorld& w = world(c);
  auto imu = std::make_shared<SimImu>(w.truth, *c.options.clock, rate,
                                      noise ? sim::ImuNoise{} : sim::ImuNoise::none(),
                                      static_cast<unsigned>(seed));
  c.handle.description = imu->describe() + " in " + w.spec.name;
  c.handle.imu = with_faults(imu, faults);
}

void sim_camera(Ctx& c) {
  const std::string name = c.p().text("camera", "cata480");
  // Mounted on a simulated vehicle (closed loop) or along the world's flight.
  const std::string vehicle_name = c.p().text("vehicle", "");
  const DeviceHandle* vehicle = vehicle_name.empty() ? nullptr : c.devices.find(vehicle_name);
  if (!vehicle_name.empty() &&
      (!vehicle || (vehicle->type != "sim_quadrotor" && vehicle->type != "sim_diff_drive"))) {
    c.p().problem("vehicle", "'" + vehicle_name +
                                 "' is not a sim_quadrotor or sim_diff_drive declared before");
    return;
  }
  // A ground robot's camera sits this high above its body frame (on the floor).
  const double height = c.p().number("height_m", 0.3);
  sim::RenderOptions o;
  o.supersampling = c.p().integer("supersampling", 1);
  // The renderer stands in for the camera hardware (sensor, readout, ISP),
  // which costs the robot's CPU nothing; its time is the simulated frame's
  // exposure -> available latency, so on a 2-core machine 2 threads halve it
  // (the robot's own nodes keep one thread each).
  o.threads = c.p().integer("threads", 1);
  if (!(o.threads >= 1 && o.threads <= 64)) c.p().problem("threads", "must be in [1, 64]");
  // Injected fault: no frame from this time on (the camera stops).
  const double stop_after = c.p().number("stop_after_s", std::numeric_limits<double>::infinity());
  if (!(stop_after >= 0)) c.p().problem("stop_after_s", "must be >= 0");
  c.p().report_unread();
  std::shared_ptr<camera::MountedCamera> model;
  try {
    model = std::make_shared<camera::MountedCamera>(camera::make_camera(name));
  } catch (const Error& e) {
    c.p().problem("camera", e.what());
    return;
  }
  if (!valid(c, o.validate("devices." + c.spec.name))) return;
  const SimWorld& w = world(c);
  auto renderer = std::make_shared<sim::Renderer>(w.spec.scene, *model, o);
  c.handle.owned.push_back(renderer);
  if (vehicle && !vehicle->ok) throw Error("its vehicle '" + vehicle_name + "' failed");
  std::shared_ptr<SimCamera> camera;
  if (vehicle && vehicle->vehicle) {
    std::shared_ptr<SimVehicle> v = vehicle->vehicle;
    c.handle.owned.push_back(v);
    camera = std::make_shared<SimCamera>(
        *renderer, [v](double) -> std::optional<Eigen::Isometry3d> { return v->true_pose(); },
        *c.options.clock);
  } else if (vehicle && vehicle->ground_vehicle) {
    std::shared_ptr<SimGroundVehicle> v = vehicle->ground_vehicle;
    c.handle.owned.push_back(v);
    camera = std::make_shared<SimCamera>(
        *renderer,
        [v, height](double) -> std::optional<Eigen::Isometry3d> {
          Eigen::Isometry3d T = v->true_pose();
          T.translation().z() += height;
          return T;
        },
        *c.options.clock);
  } else {
    camera = std::make_shared<SimCamera>(*renderer, w.truth, *c.options.clock);
  }
  camera->stop_after(stop_after);
  c.handle.camera = camera;
  c.handle.camera_model = model;
  c.handle.description = "simulated camera " + name + " in " + w.spec.name;
}

void sim_motors(Ctx& c) {
  const int count = c.p().integer("count", 4);
  if (count < 1 || count > 16) c.p().problem("count", "must be in [1, 16]");
  c.p().report_unread();
  c.handle.motors = std::make_shared<SimMotors>(static_cast<std::size_t>(std::max(1, count)));
  c.handle.description = c.handle.motors->describe();
}

void sim_battery(Ctx& c) {
  BatteryModel m;
  m.cells = c.p().integer("cells", m.cells);
  m.capacity_ah = c.p().number("capacity_ah", m.capacity_ah);
  m.internal_resistance = c.p().number("internal_resistance", m.internal_resistance);
  if (!valid(c, m.validate("devices." + c.spec.name))) return;
  c.p().report_unread();
  c.handle.battery = std::make_shared<SimBattery>(m);
  c.handle.description = "simulated " + std::to_string(m.cells) + "S battery";
}

void sim_quadrotor(Ctx& c) {
  SimVehicleOptions o;
  o.pose_sigma_m = c.p().number("pose_sigma_m", o.pose_sigma_m);
  o.pose_sigma_rad = c.p().number("pose_sigma_rad", o.pose_sigma_rad);
  o.imu_rate_hz = c.p().number("imu_rate_hz", o.imu_rate_hz);
  o.seed = static_cast<unsigned>(c.p().integer("seed", 1));
  o.vehicle.mass = c.p().number("mass", o.vehicle.mass);
  const ImuFaultOptions faults = imu_faults(c, "imu_");
  if (!valid(c, o.validate("devices." + c.spec.name))) return;
  c.p().report_unread();
  const SimWorld& w = world(c);
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  start.translation() = w.truth.position(0);
  start.linear() = Eigen::AngleAxisd(w.truth.yaw(0), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  c.handle.vehicle = std::make_shared<SimVehicle>(o, start);
  c.handle.imu = with_faults(c.handle.vehicle->imu(), faults);
  c.handle.motors = c.handle.vehicle->motors();
  c.handle.battery = c.handle.vehicle->battery();
  c.handle.description = "simulated quadrotor in " + w.spec.name;
}

void sim_diff_drive(Ctx& c) {
  sim::DifferentialDriveParams P;
  P.wheel_radius = c.p().number("wheel_radius_m", P.wheel_radius);
  P.wheel_base = c.p().number("wheel_base_m", P.wheel_base);
  P.max_wheel_speed = c.p().number("max_wheel_speed", P.max_wheel_speed);
  const int counts = c.p().integer("counts_per_revolution", 1440);
  if (counts <= 0) c.p().problem("counts_per_revolution", "must be > 0");
  if (!valid(c, P.validate("devices." + c.spec.name)) || counts <= 0) return;
  c.p().report_unread();
  const SimWorld& w = world(c);
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  start.translation() = w.truth.position(0);
  start.linear() = Eigen::AngleAxisd(w.truth.yaw(0), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  c.handle.ground_vehicle = std::make_shared<SimGroundVehicle>(P, counts, start);
  c.handle.motors = c.handle.ground_vehicle->motors();
  c.handle.description = "simulated WheelPi in " + w.spec.name;
}

const std::map<std::string, std::function<void(Ctx&)>>& factories() {
  static const std::map<std::string, std::function<void(Ctx&)>> f{
      {"mpu6050", mpu6050},
      {"ina219", ina219},
      {"pca9685", pca9685},
      {"esc", esc},
      {"hc_sr04", hc_sr04},
      {"encoder", encoder},
      {"v4l2", v4l2_camera},
      {"image_folder", image_folder_camera},
      {"sim_imu", sim_imu},
      {"sim_camera", sim_camera},
      {"sim_motors", sim_motors},
      {"sim_quadrotor", sim_quadrotor},
      {"sim_diff_drive", sim_diff_drive},
      {"sim_battery", sim_battery}};
  return f;
}

}  // namespace

std::vector<std::string> device_types() {
  std::vector<std::string> names;
  for (const auto& [name, f] : factories()) names.push_back(name);
  return names;
}

void make_device(ComponentSpec& spec, const RobotDescription& description,
                 const BuildOptions& options, DeviceSet& devices, SharedBuses& buses) {
  const auto it = factories().find(spec.type);
  if (it == factories().end()) {
    std::string known;
    for (const auto& n : device_types()) known += (known.empty() ? "" : ", ") + n;
    spec.params.problem("type", "unknown device type '" + spec.type + "' (known: " + known + ")");
    return;
  }
  DeviceHandle fresh;
  fresh.name = spec.name;
  fresh.type = spec.type;
  DeviceHandle& handle = devices.add(std::move(fresh));
  Ctx c{spec, description, options, devices, buses, handle};
  try {
    it->second(c);
    handle.ok = handle.imu || handle.motors || handle.sonar || handle.encoder || handle.camera ||
                handle.battery || handle.pwm || handle.vehicle || handle.ground_vehicle;
    if (!handle.ok && handle.error.empty()) handle.error = "not opened (see the file problems)";
  } catch (const std::exception& e) {
    // A device that does not answer (BusError), a missing GPIO chip or
    // camera, a world missing: the device's status, one line.
    handle.ok = false;
    handle.error = e.what();
  }
}

}  // namespace aploop::robot
