#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "aploop/camera/catalog.hpp"
#include "aploop/core/file_io.hpp"
#include "aploop/robot/camera_fault.hpp"
#include "aploop/robot/control_nodes.hpp"
#include "aploop/robot/epf_node.hpp"
#include "aploop/robot/imu_fault.hpp"
#include "aploop/robot/robot.hpp"
#include "aploop/robot/wheel_nodes.hpp"
#include "device_factory.hpp"

namespace aploop::robot {

// Node types of robot files: each reads its parameters (rate_hz and
// deadline_s for every node) and the device it needs.
struct RobotBuilder {
  Robot& robot;
  Problems& problems;
  std::shared_ptr<const SimWorld> world_;  ///< Not owned (aliasing pointer), may be null.
  const std::map<std::string, NodeType>& extra_types;
  const BuildOptions& build_options;
  // What --faults injects, and how many nodes each reached.
  ImuFaultOptions imu_faults;
  double camera_stop_s = std::numeric_limits<double>::infinity();
  int faulty_imus = 0, faulty_cameras = 0;

  // A node's device as the node sees it: with the injected faults for IMUs
  // and cameras, untouched for the rest.
  template <class T>
  std::shared_ptr<T> injected(std::shared_ptr<T> device) {
    return device;
  }
  std::shared_ptr<Imu> injected(std::shared_ptr<Imu> imu) {
    if (!imu_faults.any()) return imu;
    ++faulty_imus;
    return std::make_shared<FaultyImu>(std::move(imu), imu_faults);
  }
  std::shared_ptr<vo::FrameSource> injected(std::shared_ptr<vo::FrameSource> camera) {
    if (!std::isfinite(camera_stop_s)) return camera;
    ++faulty_cameras;
    return std::make_shared<FaultyCamera>(std::move(camera), *build_options.clock, camera_stop_s);
  }

  // Nothing when the options are invalid (reported: the node is not built).
  std::optional<NodeOptions> node_options(Params& p) {
    NodeOptions o;
    o.rate_hz = p.number("rate_hz", 0.0);
    o.deadline_s = p.number("deadline_s", 0.0);
    o.realtime_priority = p.integer("realtime_priority", 0);
    o.nice = p.integer("nice", 0);
    o.cpu = p.integer("cpu", -1);
    if (const std::string m = o.validate(p.owner()); !m.empty()) {
      p.problem("", m);
      return std::nullopt;
    }
    return o;
  }

  // The device a node names, which must offer `interface` (non-null member).
  DeviceHandle* device_for(Params& p, const char* interface,
                           const std::function<bool(const DeviceHandle&)>& offers) {
    const std::string name = p.required_text("device");
    if (name.empty()) return nullptr;
    const ComponentSpec* spec = robot.description_.device(name);
    if (!spec) {
      p.problem("device", "unknown device '" + name + "'");
      return nullptr;
    }
    DeviceHandle* d = robot.devices_.find(name);
    if (!d) return nullptr;  // its type was unknown: reported already
    if (d->ok && !offers(*d)) {
      p.problem("device", "'" + name + "' (" + d->type + ") is not " + interface);
      return nullptr;
    }
    return d;
  }

  // A node around a device: reads `device`, checks it offers `member`.
  template <class N, class T, class... Extra>
  N* device_node(ComponentSpec& spec, const NodeOptions& o, bool valid, const char* what,
                 std::shared_ptr<T> DeviceHandle::*member, Extra... extra) {
    Params& p = spec.params;
    DeviceHandle* d =
        device_for(p, what, [member](const DeviceHandle& h) { return h.*member != nullptr; });
    p.report_unread();
    if (!valid || !d || !d->ok) return nullptr;
    return &robot.graph_->add(std::make_unique<N>(spec.name, o, injected(d->*member), extra...));
  }

  // Adds the node when its options are valid; else their message is a problem.
  template <class N, class... Args>
  void add_if_valid(Params& p, bool valid, const std::string& problem, Args&&... args) {
    if (!problem.empty())
      p.problem("", problem);
    else if (valid)
      robot.graph_->add(std::make_unique<N>(std::forward<Args>(args)...));
  }

  void make_node(ComponentSpec& spec) {
    Params& p = spec.params;
    const std::optional<NodeOptions> valid = node_options(p);
    const NodeOptions o = valid.value_or(NodeOptions{});
    try {
      make_node(spec, o, valid.has_value());
    } catch (const Error& e) {
      p.problem("", e.what());
    }
  }

  void make_node(ComponentSpec& spec, const NodeOptions& o, bool valid) {
    Params& p = spec.params;
    Graph& g = *robot.graph_;
    const std::string& t = spec.type;
    // A node whose device failed its probe is still built from a stand-in
    // only for `check` and `graph`; `run` refuses to start before that.
    if (t == "imu") {
      const double timeout = p.number("timeout_s", 0.1);
      device_node<ImuNode>(spec, o, valid, "an IMU", &DeviceHandle::imu, timeout);
    } else if (t == "camera") {
      const double timeout = p.number("timeout_s", 0.0);
      if (!(timeout >= 0)) p.problem("timeout_s", "must be >= 0");
      device_node<CameraNode>(spec, o, valid, "a camera", &DeviceHandle::camera, timeout);
    } else if (t == "sonar") {
      device_node<SonarNode>(spec, o, valid, "a sonar", &DeviceHandle::sonar);
    } else if (t == "encoder") {
      device_node<EncoderNode>(spec, o, valid, "an encoder", &DeviceHandle::encoder);
    } else if (t == "motors") {
      if (auto* n = device_node<MotorNode>(spec, o, valid, "motors", &DeviceHandle::motors)) {
        Motors* m = &n->motors();
        g.on_safe_state(spec.name + " stop", [m] { m->stop(); });
      }
    } else if (t == "epf") {
      epf::Options f;
      const bool enabled = p.boolean("enabled", true);
      const std::string mode = p.text("mode", "improved");
      if (mode == "reference")
        f.mode = epf::Mode::kReference;
      else if (mode != "improved")
        p.problem("mode", "'" + mode + "': must be improved or reference");
      f.window = p.integers("window", {});
      f.tau = p.number("tau", f.tau);
      f.outlier_stage = p.boolean("outlier_stage", f.outlier_stage);
      f.noise_sigma = p.number("noise_sigma", f.noise_sigma);
      p.report_unread();
      add_if_valid<EpfNode>(p, valid, f.validate(p.owner()), spec.name, o, f, enabled);
    } else if (t == "evo") {
      device_node<EvoNode>(spec, o, valid, "a camera", &DeviceHandle::camera_model);
    } else if (t == "battery") {
      device_node<BatteryNode>(spec, o, valid, "a battery", &DeviceHandle::battery);
    } else if (t == "sim_vehicle") {
      device_node<VehicleNode>(spec, o, valid, "a simulated vehicle", &DeviceHandle::vehicle);
    } else if (t == "pose_fix") {
      const double dropout = p.number("dropout_s", std::numeric_limits<double>::infinity());
      device_node<PoseFixNode>(spec, o, valid, "a simulated vehicle", &DeviceHandle::vehicle,
                               dropout);
    } else if (t == "pose_imu_filter") {
      PoseImuFilterOptions f;
      f.attitude_gain = p.number("attitude_gain", f.attitude_gain);
      f.position_gain = p.number("position_gain", f.position_gain);
      f.velocity_gain = p.number("velocity_gain", f.velocity_gain);
      f.bias_gain = p.number("bias_gain", f.bias_gain);
      const double imu_timeout = p.number("imu_timeout_s", 0.1);
      if (!(imu_timeout > 0)) p.problem("imu_timeout_s", "must be > 0");
      p.report_unread();
      add_if_valid<EstimatorNode>(p, valid, f.validate(p.owner()), spec.name, o, f, imu_timeout);
    } else if (t == "evo_ekf") {
      EvoEkfOptions f;
      f.max_replay_s = p.number("max_replay_s", f.max_replay_s);
      f.max_imu_only_s = p.number("max_imu_only_s", f.max_imu_only_s);
      f.static_window_s = p.number("static_window_s", f.static_window_s);
      const double imu_timeout = p.number("imu_timeout_s", 0.1);
      if (!(imu_timeout > 0)) p.problem("imu_timeout_s", "must be > 0");
      // The take-off pose in the mission frame [x, y, z, yaw]; "world": the
      // start of the --sim flight (where the simulated robot is placed).
      const std::string start_from = p.text("start", "world");
      p.report_unread();
      if (start_from != "world")
        p.problem("start", "'" + start_from + "': only 'world' (the --sim flight's start) so far");
      if (const std::string m = f.validate(p.owner()); !m.empty())
        p.problem("", m);
      else if (valid && start_from == "world") {
        if (!world_) throw Error("start 'world' needs --sim WORLD");
        g.add(std::make_unique<EvoEkfNode>(spec.name, o, f, world_->truth.position(0),
                                           world_->truth.yaw(0), imu_timeout));
      }
    } else if (t == "quad_controller") {
      QuadControllerOptions c;
      const std::string path = p.text("path", "world");
      c.mass = p.number("mass", c.mass);
      c.position_gain = p.number("position_gain", c.position_gain);
      c.max_velocity = p.number("max_velocity", c.max_velocity);
      FlightSupervisorOptions sup;
      sup.fix_timeout_s = p.number("fix_timeout_s", sup.fix_timeout_s);
      sup.descent_speed = p.number("descent_speed", sup.descent_speed);
      sup.imu_loss_hover_s = p.number("imu_loss_hover_s", sup.imu_loss_hover_s);
      const double imu_timeout = p.number("imu_timeout_s", 0.1);
      if (!(imu_timeout > 0)) p.problem("imu_timeout_s", "must be > 0");
      p.report_unread();
      if (const std::string m = sup.validate(p.owner()); !m.empty()) p.problem("", m);
      if (path != "world")
        p.problem("path", "'" + path + "': only 'world' (the --sim flight) so far");
      if (const std::string m = c.validate(p.owner()); !m.empty())
        p.problem("", m);
      else if (valid && path == "world") {
        if (!world_) throw Error("path 'world' needs --sim WORLD");
        g.add(std::make_unique<ControllerNode>(
            spec.name, o, c, std::shared_ptr<const sim::FlightTrajectory>(world_, &world_->truth),
            sup, imu_timeout));
      }
    } else if (t == "quad_mixer") {
      QuadMixerOptions m;
      m.arm = p.number("arm", m.arm);
      m.thrust_coefficient = p.number("thrust_coefficient", m.thrust_coefficient);
      m.drag_coefficient = p.number("drag_coefficient", m.drag_coefficient);
      m.max_rotor_speed = p.number("max_rotor_speed", m.max_rotor_speed);
      m.full_voltage = p.number("full_voltage", m.full_voltage);
      p.report_unread();
      add_if_valid<MixerNode>(p, valid, m.validate(p.owner()), spec.name, o, m);
    } else if (t == "sim_ground_vehicle") {
      device_node<GroundVehicleNode>(spec, o, valid, "a simulated WheelPi",
                                     &DeviceHandle::ground_vehicle);
    } else if (t == "wheel_odometry") {
      const double base = p.number("wheel_base_m", 0.14);
      // Where the robot starts, in the frame its waypoints are given in.
      const std::vector<double> start = p.numbers("start", {0.0, 0.0, 0.0});
      p.report_unread();
      if (start.size() != 3) p.problem("start", "must be [x, y, heading]");
      if (!(base > 0)) {
        p.problem("wheel_base_m", "must be > 0");
      } else if (valid && start.size() == 3) {
        g.add(std::make_unique<WheelOdometryNode>(spec.name, o, base,
                                                  Pose2{start[0], start[1], start[2]}));
      }
    } else if (t == "waypoint_follower") {
      WaypointFollowerOptions f;
      f.cruise_speed = p.number("cruise_speed", f.cruise_speed);
      f.arrive_radius = p.number("arrive_radius", f.arrive_radius);
      f.wheel_radius = p.number("wheel_radius_m", f.wheel_radius);
      f.wheel_base = p.number("wheel_base_m", f.wheel_base);
      f.max_wheel_speed = p.number("max_wheel_speed", f.max_wheel_speed);
      const std::vector<double> xy = p.numbers("waypoints", {});
      p.report_unread();
      std::vector<std::pair<double, double>> waypoints;
      for (std::size_t i = 0; i + 1 < xy.size(); i += 2) waypoints.emplace_back(xy[i], xy[i + 1]);
      if (xy.empty() || xy.size() % 2 != 0)
        p.problem("waypoints", "must be a non-empty list x0, y0, x1, y1, ...");
      else if (const std::string m = f.validate(p.owner()); !m.empty())
        p.problem("", m);
      else if (valid)
        g.add(std::make_unique<WaypointNode>(spec.name, o, f, waypoints));
    } else if (t == "trajectory") {
      p.report_unread();
      if (valid)
        robot.recorders_.push_back(&g.add(std::make_unique<TrajectoryRecorder>(spec.name)));
    } else if (auto extra = extra_types.find(t); extra != extra_types.end()) {
      NodeTypeContext ctx{robot.description_.name, spec.name, o, p, g, valid};
      extra->second(ctx);
      p.report_unread();
    } else {
      std::string others;
      for (const auto& [name, type] : extra_types) others += ", " + name;
      p.problem("type",
                "unknown node type '" + t +
                    "' (known: battery, camera, encoder, epf, evo, evo_ekf, imu, motors, pose_fix, "
                    "pose_imu_filter, quad_controller, quad_mixer, sim_ground_vehicle, "
                    "sim_vehicle, sonar, trajectory, waypoint_follower, wheel_odometry" +
                    others + ")");
    }
  }
};

std::unique_ptr<Robot> Robot::build(const std::string& text, const std::filesystem::path& file,
                                    const BuildOptions& options) {
  APLOOP_CHECK(options.clock != nullptr);
  std::unique_ptr<Robot> robot(new Robot());
  Problems problems(file.string());
  robot->description_ = parse_robot_description(text, file, problems);
  robot->graph_ = std::make_unique<Graph>(options.clock);
  SharedBuses buses;
  for (ComponentSpec& d : robot->description_.devices)
    make_device(d, robot->description_, options, robot->devices_, buses);
  RobotBuilder builder{*robot,
                       problems,
                       options.world
                           ? std::shared_ptr<const SimWorld>(std::shared_ptr<void>(), options.world)
                           : nullptr,
                       options.node_types,
                       options,
                       {}};
  for (const InjectedFault& f : options.faults) {
    if (f.kind == InjectedFaultKind::kImuNan) builder.imu_faults.nan_after_s = f.at_s;
    if (f.kind == InjectedFaultKind::kImuStop) builder.imu_faults.stop_after_s = f.at_s;
    if (f.kind == InjectedFaultKind::kCameraStop) builder.camera_stop_s = f.at_s;
  }
  std::set<std::string> node_names;
  for (ComponentSpec& n : robot->description_.nodes) {
    builder.make_node(n);
  }
  // Connections: every one is tried, so all mismatches are reported.
  for (const ConnectionSpec& c : robot->description_.connections) {
    const auto node_of = [](const std::string& end) { return end.substr(0, end.find('.')); };
    const auto declared = [&](const std::string& end) {
      for (const auto& n : robot->description_.nodes)
        if (n.name == node_of(end)) return true;
      return false;
    };
    if (!declared(c.from) || !declared(c.to)) {
      problems.add(c.line, "connections",
                   c.from + " -> " + c.to + ": unknown node '" +
                       (declared(c.from) ? node_of(c.to) : node_of(c.from)) + "'");
      continue;
    }
    // A node missing from the graph failed its device: not a connection problem.
    if (!robot->graph_->find(node_of(c.from)) || !robot->graph_->find(node_of(c.to))) continue;
    try {
      robot->graph_->connect(c.from, c.to, c.policy);
    } catch (const Error& e) {
      std::string what = e.what();
      if (what.rfind("graph: ", 0) == 0) what = what.substr(7);
      problems.add(c.line, "connections", what);
    }
  }
  problems.throw_if_any();
  // A fault asked for on the command line that reaches no node would make
  // a run that tests nothing.
  for (const InjectedFault& f : options.faults) {
    const bool camera = f.kind == InjectedFaultKind::kCameraStop;
    require((camera ? builder.faulty_cameras : builder.faulty_imus) > 0, [&] {
      return "--faults " + to_string(FaultPlan{f}) + ": " + file.string() + " has no " +
             (camera ? "camera" : "imu") + " node to inject it into";
    });
  }
  return robot;
}

std::unique_ptr<Robot> Robot::load(const std::filesystem::path& file, const BuildOptions& options) {
  return build(read_text_file(file), file, options);
}

}  // namespace aploop::robot
