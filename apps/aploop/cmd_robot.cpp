// aploop robot: check, draw and run a robot description (robots/*.yaml).
#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <thread>

#include "aploop/core/error.hpp"
#include "aploop/core/log.hpp"
#include "aploop/core/output.hpp"
#include "aploop/eval/trajectory.hpp"
#include "aploop/robot/description.hpp"
#include "aploop/robot/flight_metrics.hpp"
#include "aploop/robot/robot.hpp"
#include "aploop/robot/run_report.hpp"
#include "command.hpp"
// The fleet's node types are optional: a build without the fleet module
// (the Raspberry Pi build) runs every robot file without ROS 2 topic nodes.
#if APLOOP_CLI_FLEET
#include "aploop/fleet/dds_transport.hpp"
#include "aploop/fleet/robot_nodes.hpp"
#endif

namespace aploop::cli::cmd_robot {
namespace {

namespace robot = aploop::robot;

// SIGINT only sets a flag (nothing else is async-signal-safe); a watcher
// thread turns it into the graph's stop request.
volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_sigint(int) { g_interrupted = 1; }

#if APLOOP_CLI_FLEET
// The transport of a robot file's topic bridges (the fleet's ros_publish and
// ros_subscribe nodes): Cyclone DDS on ROS_DOMAIN_ID for `run`, opened with
// the first such node; an in-process bus for `check`, which sends nothing.
// Declared before the robot it serves, so it outlives the robot's graph.
class FleetLink {
 public:
  explicit FleetLink(bool dds) : dds_(dds) {}
  robot::BuildOptions options(std::shared_ptr<robot::Clock> clock, const robot::SimWorld* world,
                              robot::FaultPlan faults = {}) {
    robot::BuildOptions o{std::move(clock), world, {}, std::move(faults)};
    aploop::fleet::add_node_types(o.node_types, [this]() -> aploop::fleet::Transport& {
      if (!transport_) {
        transport_ = dds_ ? aploop::fleet::make_dds_transport({})
                          : aploop::fleet::make_in_process_transport();
      }
      return *transport_;
    });
    return o;
  }

 private:
  bool dds_;
  std::unique_ptr<aploop::fleet::Transport> transport_;
};
#else
// Without the fleet module there are no topic bridges: a robot file that
// names one gets the robot library's "unknown node type" (exit 2).
class FleetLink {
 public:
  explicit FleetLink(bool) {}
  robot::BuildOptions options(std::shared_ptr<robot::Clock> clock, const robot::SimWorld* world,
                              robot::FaultPlan faults = {}) {
    return {std::move(clock), world, {}, std::move(faults)};
  }
};
#endif

struct RobotArgs {
  std::string file, world, out, preset = "full", faults, clock = "steady";
  double duration = 0.0;
  bool dot = false, overwrite = false;
};

std::unique_ptr<robot::SimWorld> make_world(const RobotArgs& a) {
  if (a.world.empty()) return nullptr;
  return std::make_unique<robot::SimWorld>(a.world, aploop::sim::parse_preset(a.preset));
}

// The robot file and the simulated world, shared by check and run.
void add_robot_and_world(CLI::App& cmd, RobotArgs& args) {
  cmd.add_option("ROBOT", args.file, "Robot description (YAML)")->required();
  cmd.add_option("--sim", args.world, "Simulated world for the sim_* devices (aploop sim scenes)");
  cmd.add_option("--preset", args.preset, "Flight of the world: short or full")
      ->capture_default_str();
}

// One line per device: "imu (mpu6050): ok: MPU-6050 at 0x68 on /dev/i2c-1".
bool print_devices(robot::Robot& r) {
  for (const auto& d : r.devices().all())
    std::cout << d->name << " (" << d->type
              << "): " << (d->ok ? "ok: " + d->description : "failed: " + d->error) << "\n";
  return r.devices().all_ok();
}

void setup_check(CLI::App& parent, aploop::cli::Context& ctx) {
  auto args = std::make_shared<RobotArgs>();
  auto* cmd = parent.add_subcommand(
      "check", "Validate a robot file and probe each device (one line ok/failed each)");
  cmd->footer(
      "Exit codes: 2 when the file has problems (all listed on one line), 1 when a device\n"
      "failed its probe, 0 when everything answered.\n"
      "Example: aploop robot check robots/flypi.yaml\n"
      "         aploop robot check robots/flypi-sim.yaml --sim office");
  add_robot_and_world(*cmd, *args);
  cmd->callback([args, &ctx] {
    const auto world = make_world(*args);
    FleetLink fleet(false);
    auto r = robot::Robot::load(args->file,
                                fleet.options(std::make_shared<robot::SteadyClock>(), world.get()));
    if (!print_devices(*r)) ctx.exit_code = aploop::cli::kExitNegative;
  });
}

void setup_graph(CLI::App& parent, aploop::cli::Context&) {
  auto args = std::make_shared<RobotArgs>();
  auto* cmd = parent.add_subcommand("graph", "Print the node graph of a robot file");
  cmd->footer(
      "Opens no device. Render with Graphviz:\n"
      "Example: aploop robot graph robots/flypi.yaml --dot | dot -Tpng -o flypi.png");
  cmd->add_option("ROBOT", args->file, "Robot description (YAML)")->required();
  cmd->add_flag("--dot", args->dot, "Graphviz dot (the only format so far)");
  cmd->callback([args] {
    aploop::require(args->dot, "aploop robot graph: choose a format (--dot)");
    std::cout << robot::description_dot(robot::read_robot_description(args->file));
  });
}

void setup_run(CLI::App& parent, aploop::cli::Context& ctx) {
  auto args = std::make_shared<RobotArgs>();
  auto* cmd = parent.add_subcommand("run", "Run a robot's node graph and write a run summary");
  cmd->footer(
      "Runs until --duration (on the steady clock), Ctrl-C or a fault; a fault stops the\n"
      "graph through the safe-state actions (motors to zero) and exits 1. Writes\n"
      "summary.txt, summary.json (per-node CPU, deadline misses, latency p50/p99, drops,\n"
      "faults), a TUM file per trajectory node and, with --sim, path.tum (the world's flight).\n"
      "With trajectory nodes named truth and intended (and estimate), flight.txt: tracking\n"
      "RMSE/max of the truth against the controller's setpoints, landing errors.\n"
      "--faults injects faults at times of the run (graph clock, from 0), where the imu and\n"
      "camera nodes read their devices: imu-nan@T (every IMU sample NaN), imu-stop@T (no\n"
      "more samples), camera-stop@T (no more frames); the summary names each with the faults\n"
      "and safe reactions that followed.\n"
      "--clock lockstep (simulated devices only) runs on a simulated clock that moves to the\n"
      "next periodic step whenever every node is idle: as fast as the machine computes it,\n"
      "and the same on a slow or loaded machine; misses and latencies then measure nothing.\n"
      "Example: aploop robot run robots/flypi-sim.yaml --sim office --duration 5 --out "
      "out/flypi\n"
      "         aploop robot run robots/flypi-sim-posefix.yaml --sim office --duration 40 "
      "--clock lockstep --out out/fast\n"
      "         aploop robot run robots/flypi-sim-posefix.yaml --sim office --duration 10 "
      "--faults imu-nan@4s --out out/nan");
  add_robot_and_world(*cmd, *args);
  cmd->add_option("--duration", args->duration, "Seconds to run (0: until Ctrl-C or a fault)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Output folder")->required();
  cmd->add_flag("--overwrite", args->overwrite, "Replace an --out folder that aploop wrote");
  cmd->add_option("--faults", args->faults,
                  "Faults to inject, KIND@SECONDS[,...]: imu-nan, imu-stop, camera-stop "
                  "(e.g. imu-nan@5s,camera-stop@8s)");
  cmd->add_option("--clock", args->clock, "steady (real time) or lockstep (simulated, see below)")
      ->check(CLI::IsMember({"steady", "lockstep"}))
      ->capture_default_str();
  cmd->callback([args, &ctx] {
    aploop::require(args->duration >= 0, "--duration: must be >= 0");
    const bool lockstep = args->clock == "lockstep";
    aploop::require(!lockstep || args->duration > 0,
                    "--clock lockstep: needs a --duration > 0 (nothing stops a simulated clock)");
    aploop::require(!lockstep || !args->world.empty(),
                    "--clock lockstep: needs --sim WORLD (real devices run in real time)");
    robot::FaultPlan faults = robot::parse_fault_plan(args->faults);
    const aploop::OutputRules rules{{args->file}, args->overwrite};
    aploop::check_output_folder(args->out, rules);  // before any device is touched
    const auto world = make_world(*args);
    auto steady = std::make_shared<robot::SteadyClock>();
    std::shared_ptr<robot::Clock> clock = steady;
    if (lockstep) clock = std::make_shared<robot::SimClock>();
    FleetLink fleet(true);
    auto r = robot::Robot::load(args->file, fleet.options(clock, world.get(), faults));
    if (!r->devices().all_ok()) {
      // One line naming every device that does not answer (exit 2, nothing
      // written); `robot check` lists them one per line.
      std::string failed;
      std::size_t n = 0;
      for (const auto& d : r->devices().all())
        if (!d->ok) failed += std::string(n++ ? "; " : "") + d->name + ": " + d->error;
      throw aploop::Error(args->file + ": " + std::to_string(n) +
                          (n == 1 ? " device does not answer: " : " devices do not answer: ") +
                          failed);
    }
    steady->restart();  // the run, and the simulated flight, start at 0 (a SimClock is at 0)
    std::stop_source stop;
    g_interrupted = 0;
    auto previous = std::signal(SIGINT, on_sigint);
    std::jthread watcher([&stop](std::stop_token done) {
      while (!done.stop_requested()) {
        if (g_interrupted) stop.request_stop();
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    });
    APLOOP_LOG(info, "robot run: started " + r->description().name + " (" +
                         std::to_string(r->graph().size()) + " nodes); Ctrl-C stops it");
    robot::RunSummary summary = r->graph().run({args->duration, lockstep}, stop.get_token());
    summary.injected = std::move(faults);
    watcher.request_stop();
    watcher.join();
    std::signal(SIGINT, previous);

    aploop::StagedFolder out(args->out, rules);
    const std::string text = robot::format_run_summary(summary);
    aploop::write_text_atomically(out.path() / "summary.txt", text);
    aploop::write_text_atomically(out.path() / "summary.json", robot::run_summary_json(summary));
    for (const robot::TrajectoryRecorder* rec : r->recorders())
      aploop::write_text_atomically(out.path() / (rec->name() + ".tum"),
                                    aploop::eval::format_tum(rec->trajectory()));
    // A closed-loop flight's figures, when the robot records its truth and
    // the controller's setpoints (and its estimate).
    std::string flight;
    {
      const robot::TrajectoryRecorder *truth = nullptr, *intended = nullptr, *estimate = nullptr;
      for (const robot::TrajectoryRecorder* rec : r->recorders()) {
        if (rec->name() == "truth") truth = rec;
        if (rec->name() == "intended") intended = rec;
        if (rec->name() == "estimate") estimate = rec;
      }
      if (truth && intended && truth->trajectory().size() >= 2) {
        flight = robot::format_flight_metrics(robot::flight_metrics(
                     truth->trajectory(), intended->trajectory(),
                     estimate ? estimate->trajectory() : aploop::eval::Trajectory{})) +
                 robot::format_fault_count(summary) + robot::format_injected_faults(summary);
        aploop::write_text_atomically(out.path() / "flight.txt", flight);
      }
    }
    if (world) {
      // The world's designed flight over the run, at 100 Hz: the truth of the
      // open-loop sim devices, the intended path of a closed loop.
      aploop::eval::Trajectory truth;
      const double end = std::min(world->truth.duration(), summary.end_time);
      for (double t = 0; t <= end; t += 0.01) {
        truth.stamps.push_back(t);
        truth.poses.push_back(world->truth.state(t).T_world_body);
      }
      aploop::write_text_atomically(out.path() / "path.tum", aploop::eval::format_tum(truth));
    }
    out.commit();
    std::cout << text << flight << "wrote " << args->out << "\n";
    if (!summary.ok()) ctx.exit_code = aploop::cli::kExitNegative;
  });
}

void setup_robot(CLI::App& app, aploop::cli::Context& ctx) {
  auto* cmd = app.add_subcommand("robot", "Robot runtime: check, graph and run robot files");
  cmd->require_subcommand(1);
  cmd->footer("Example: aploop robot check robots/flypi.yaml");
  setup_check(*cmd, ctx);
  setup_graph(*cmd, ctx);
  setup_run(*cmd, ctx);
}

}  // namespace

APLOOP_COMMAND("robot", setup_robot);

}  // namespace aploop::cli::cmd_robot
