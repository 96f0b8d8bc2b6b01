// Faults while flying (issue 12, "Bad input and faults"): the FlyPi graph on
// pose fixes, in lockstep on a simulated clock (Graph::idle keeps the
// reactive nodes in step, so the flight does not depend on the machine),
// with an injected IMU fault or a camera (pose fixes) that stops. Each
// flight must end landed, upright, motors at zero, the fault counted and
// named in the run summary.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "aploop/robot/robot.hpp"
#include "aploop/robot/run_report.hpp"
#include "aploop/robot/sim_vehicle.hpp"
#include "test_support.hpp"

namespace aploop::robot {
namespace {

using namespace std::chrono_literals;

const SimWorld& office() {
  static const SimWorld w("office", sim::Preset::kFull);
  return w;
}

// `fault` goes into the quadrotor's parameters, `dropout` into pose_fix.
// The vehicle node steps at the controller's 400 Hz (its physics integrate
// at 1 kHz inside): fewer distinct wake-up times, a faster lockstep.
std::string flypi(const std::string& fault, const std::string& dropout = "") {
  return R"(format: aploop-robot 1
name: flypi-fault
devices:
  quad: {type: sim_quadrotor, seed: 1)" +
         fault + R"(}
nodes:
  vehicle: {type: sim_vehicle, device: quad, rate_hz: 400}
  imu_reader: {type: imu, device: quad, rate_hz: 200, timeout_s: 0.1}
  pose_fix: {type: pose_fix, device: quad, rate_hz: 30)" +
         dropout + R"(}
  battery_monitor: {type: battery, device: quad, rate_hz: 10}
  estimator: {type: pose_imu_filter}
  controller: {type: quad_controller, path: world, rate_hz: 400}
  mixer: {type: quad_mixer}
  motor_out: {type: motors, device: quad}
  truth: {type: trajectory}
connections:
  - {from: imu_reader.imu, to: estimator.imu, policy: fifo, capacity: 64}
  - {from: pose_fix.pose, to: estimator.pose, policy: fifo, capacity: 4}
  - {from: estimator.state, to: controller.state, policy: latest}
  - {from: controller.wrench, to: mixer.wrench, policy: latest}
  - {from: battery_monitor.battery, to: mixer.battery, policy: latest}
  - {from: mixer.throttle, to: motor_out.throttle, policy: latest}
  - {from: vehicle.truth, to: truth.pose, policy: fifo, capacity: 64}
)";
}

// Where the robot was at time t (the truth is recorded at 100 Hz).
Eigen::Vector3d truth_at(const eval::Trajectory& truth, double t) {
  for (std::size_t i = 0; i < truth.size(); ++i)
    if (truth.stamps[i] >= t) return truth.poses[i].translation();
  return truth.poses.back().translation();
}

struct FaultFlight {
  RunSummary summary;
  eval::Trajectory truth;
  std::array<double, 4> throttle{};
};

FaultFlight fly_with(const std::string& text, double duration_s) {
  auto clock = std::make_shared<SimClock>();
  auto robot = Robot::build(text, "flypi-fault.yaml", {clock, &office(), {}, {}});
  Graph& g = robot->graph();
  // Sleepers on the clock: the five periodic nodes and run() itself.
  testing::Lockstep driver(*clock, 6, [&g] { return g.idle(); });
  FaultFlight f;
  f.summary = testing::within(120s, "fault flight", [&] { return g.run({duration_s}); });
  for (const TrajectoryRecorder* r : robot->recorders()) f.truth = r->trajectory();
  f.throttle = robot->devices().find("quad")->vehicle->throttle();
  return f;
}

const Fault* find_fault(const RunSummary& s, const std::string& source, const std::string& what) {
  for (const Fault& f : s.faults)
    if (f.source == source && f.what.find(what) != std::string::npos) return &f;
  return nullptr;
}

// Landed (on the floor, the office's is z = 0), upright, motors at zero,
// nothing fatal, and (`max_drift_m`) not far from where the fault struck.
void expect_landed_safely(const FaultFlight& f, double fault_t, double max_drift_m) {
  ASSERT_GE(f.truth.size(), 2u);
  const Eigen::Isometry3d& end = f.truth.poses.back();
  EXPECT_LT(end.translation().z(), 0.03) << end.translation().transpose();
  const double up = (end.linear() * Eigen::Vector3d::UnitZ()).z();
  EXPECT_LT(std::acos(std::clamp(up, -1.0, 1.0)), 0.1) << "tilt [rad]";
  for (double u : f.throttle) EXPECT_EQ(u, 0.0);
  const Eigen::Vector3d at_fault = truth_at(f.truth, fault_t);
  EXPECT_GT(at_fault.z(), 0.5) << "the fault must strike in flight";
  const double drift = (end.translation() - at_fault).head<2>().norm();
  EXPECT_LT(drift, max_drift_m);
  std::printf("landed %.3f m from where the fault struck, tilt %.4f rad\n", drift,
              std::acos(std::clamp(up, -1.0, 1.0)));
  // Nothing was fatal: the graph ran to its end, the faults were handled.
  EXPECT_EQ(f.summary.stop_reason, "duration");
  for (const Fault& x : f.summary.faults) EXPECT_FALSE(x.fatal) << x.source << ": " << x.what;
  EXPECT_NE(format_run_summary(f.summary).find("faults: "), std::string::npos);
}

// The IMU-loss landing's horizontal drift. The supervisor holds the position
// where the IMU was lost while vision poses correct the observer, so the
// bound is the controller's tracking on pose fixes: 0.064 m at most over the
// whole figure-of-eight (bench/robot_flight, docs/robot.md), so 0.1 m.
// Measured (session 2026-12-25): 0.034 m; landing level instead (no hold)
// gave 0.14 m, and the motor model alone (corrections off) 0.71 m, so the
// bound fails when either the hold or the vision corrections stop working.
constexpr double kImuLossDrift = 0.1;

TEST(FaultFlight, AnImuThatTurnsNanHoversThenLands) {
  const FaultFlight f = fly_with(flypi(", imu_nan_after_s: 3.0"), 9.0);
  const Fault* imu = find_fault(f.summary, "imu_reader", "non-finite sample at t = 3");
  ASSERT_NE(imu, nullptr) << format_run_summary(f.summary);
  EXPECT_NE(imu->what.find("IMU lost"), std::string::npos);
  const Fault* ctl = find_fault(f.summary, "controller", "IMU lost");
  ASSERT_NE(ctl, nullptr) << format_run_summary(f.summary);
  // Seen by the controller within its 0.1 s timeout (plus a control period).
  EXPECT_GE(ctl->time, 3.0);
  EXPECT_LE(ctl->time, 3.0 + 0.1 + 0.01);
  EXPECT_NE(find_fault(f.summary, "controller", "landed: motors off"), nullptr);
  expect_landed_safely(f, 3.0, kImuLossDrift);
}

TEST(FaultFlight, AnImuThatStopsHoversThenLands) {
  const FaultFlight f = fly_with(flypi(", imu_stop_after_s: 3.0"), 9.0);
  const Fault* imu = find_fault(f.summary, "imu_reader", "(stopped): IMU lost");
  ASSERT_NE(imu, nullptr) << format_run_summary(f.summary);
  EXPECT_NE(find_fault(f.summary, "controller", "IMU lost"), nullptr);
  EXPECT_NE(find_fault(f.summary, "controller", "landed: motors off"), nullptr);
  expect_landed_safely(f, 3.0, kImuLossDrift);
}

// The camera stopping is "no fresh pose": the supervisor lands on the IMU
// alone, level without holding the position (dead reckoning), while the
// path was still moving it: 0.96 m here, so only the landing itself is
// bounded (the drift of this landing from a hover is bounded in
// SimFlight.LandsWhenThePoseFixesStop).
TEST(FaultFlight, APoseSourceThatStopsLands) {
  const FaultFlight f = fly_with(flypi("", ", dropout_s: 3.0"), 8.0);
  EXPECT_NE(find_fault(f.summary, "controller", "no fresh pose"), nullptr)
      << format_run_summary(f.summary);
  EXPECT_NE(find_fault(f.summary, "controller", "landed: motors off"), nullptr);
  expect_landed_safely(f, 3.0, 3.0);
}

TEST(FaultFlight, InjectedFaultsAreCheckedLikeEveryParameter) {
  const std::string e = testing::error_of([] {
    Robot::build(flypi(", imu_nan_after_s: -1"), "bad.yaml",
                 {std::make_shared<SimClock>(), &office(), {}, {}});
  });
  EXPECT_NE(e.find("bad.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("nan_after_s"), std::string::npos) << e;
}

}  // namespace
}  // namespace aploop::robot
