// The mission's touch-down (issue 12, seed 5 of the lockstep flights): once
// down at the end of a landing path the controller stops the motors and
// tells the EKF, which then does not call the floor's stop of a skid a
// divergence. Nodes stepped by hand on a SimClock (no graph threads).

#include "aploop/robot/land_detector.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "aploop/robot/control_nodes.hpp"
#include "aploop/robot/edge.hpp"
#include "aploop/robot/wakeup.hpp"

namespace aploop::robot {
namespace {

double min_jerk(double x) {  // 0 -> 1 on [0, 1]
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10 - 15 * x + 6 * x * x);
}

// From 0.1 m up to 1 m and back down to 0.1 m at the same spot, in 5 s.
std::shared_ptr<const sim::FlightTrajectory> hop() {
  return std::make_shared<const sim::FlightTrajectory>(
      [](double t) {
        const double z = 0.1 + 0.9 * (min_jerk((t - 0.5) / 2.0) - min_jerk((t - 2.5) / 2.0));
        return sim::Waypoint{{0.0, 0.0, z}, 0.0};
      },
      5.0);
}

EstimatedState at(double t, double z) {
  EstimatedState e;
  e.t = t;
  e.p_world = {0.0, 0.0, z};
  return e;
}

// Hands a node's input messages and collects its outputs.
template <class T>
EdgeQueue<T>& feed(Input<T>& in, Wakeup& w) {
  return dynamic_cast<EdgeQueue<T>&>(in.attach(EdgePolicy{EdgePolicy::Kind::kFifo, 1024}, w));
}

class Probe final : public Node {
 public:
  Probe() : Node("probe", {}) {}
  Input<ControlOutput>& wrench = add_input<ControlOutput>("wrench");
  Input<double>& landed = add_input<double>("landed");
  void step(StepContext&) override {}
};

class StateProbe final : public Node {
 public:
  StateProbe() : Node("state_probe", {}) {}
  Input<EstimatedState>& in = add_input<EstimatedState>("state");
  void step(StepContext&) override {}
};

struct Controlled {
  SimClock clock;
  Wakeup wakeup;
  std::vector<double> latencies;
  std::vector<std::string> faults;
  ControllerNode controller{"controller", NodeOptions{400.0}, QuadControllerOptions{}, hop()};
  Probe probe;
  EdgeQueue<EstimatedState>& estimates = feed(controller.in, wakeup);
  Controlled() {
    controller.out.link(feed(probe.wrench, wakeup));
    controller.landed.link(feed(probe.landed, wakeup));
  }
  // One controller step at `t` on an estimate at height z; its thrust.
  double step(double t, double z) {
    clock.advance_to(t);
    estimates.push({t, at(t, z)});
    StepContext ctx(clock, {}, latencies, [this](const std::string& w) { faults.push_back(w); });
    controller.step(ctx);
    std::optional<Stamped<ControlOutput>> c = probe.wrench.take_latest();
    return c ? c->value.thrust : -1.0;
  }
};

TEST(LandDetector, FindsTheFinalDescentOfAPathThatLands) {
  const LandDetector d(*hop(), {});
  EXPECT_TRUE(d.enabled());
  // The hop is above 0.15 m until about 4.3 s (min-jerk: 5.6 % of the way).
  EXPECT_GT(d.final_descent_from(), 4.0);
  EXPECT_LT(d.final_descent_from(), 4.6);
  // A path that ends in the air does not land.
  const sim::FlightTrajectory up(
      [](double t) {
        return sim::Waypoint{{0, 0, 0.1 + 0.2 * t}, 0};
      },
      3.0);
  LandDetector hover(up, {});
  EXPECT_FALSE(hover.enabled());
  EXPECT_FALSE(hover.update(10.0, at(10.0, 0.1)));
}

TEST(LandDetector, AtTheTakeOffTheRobotIsNotLanded) {
  LandDetector d(*hop(), {});
  EXPECT_FALSE(d.update(0.2, at(0.2, 0.1)));  // on the pad, before the climb
  EXPECT_FALSE(d.update(2.5, at(2.5, 1.0)));
  EXPECT_TRUE(d.update(4.8, at(4.8, 0.13)));  // final descent, within 5 cm
  EXPECT_TRUE(d.update(4.9, at(4.9, 1.0)));   // latched
  EXPECT_DOUBLE_EQ(*d.landed_at(), 4.8);
}

TEST(ControllerNode, StopsItsMotorsOnceDownAtTheMissionsEnd) {
  Controlled c;
  EXPECT_GT(c.step(0.0, 0.1), 0.0);
  EXPECT_GT(c.step(2.5, 1.0), 1.0);  // flying: about m g = 5.9 N
  EXPECT_FALSE(c.probe.landed.take());
  // The estimate on the pad in the final descent: down, motors off, told once.
  EXPECT_EQ(c.step(4.9, 0.1), 0.0);
  const std::optional<Stamped<double>> landed = c.probe.landed.take();
  ASSERT_TRUE(landed.has_value());
  EXPECT_NEAR(landed->value, 4.9, 1e-9);
  EXPECT_EQ(c.step(5.5, 0.1), 0.0);  // stays off
  EXPECT_EQ(c.step(6.0, 0.4), 0.0);  // whatever the estimate does then
  EXPECT_FALSE(c.probe.landed.take());
  EXPECT_TRUE(c.faults.empty()) << c.faults.front();  // the mission's end is no fault
}

TEST(ControllerNode, AnEstimateThatReadsHighLandsAtTheSettleTime) {
  Controlled c;
  c.step(0.0, 0.1);
  c.step(2.5, 1.0);
  EXPECT_GT(c.step(4.9, 0.4), 0.0);  // 0.3 m high: still flying ...
  EXPECT_GT(c.step(5.4, 0.4), 0.0);
  EXPECT_EQ(c.step(5.55, 0.4), 0.0);  // ... until 0.5 s after the path's end
  EXPECT_TRUE(c.probe.landed.take().has_value());
}

// EVO motions of 0.5 m per frame with a tiny covariance while the IMU says
// the robot stands: in flight the filter fuses them (its start is uncertain)
// and moves; after the touch-down nothing may move the held estimate.
struct Filtered {
  SimClock clock;
  Wakeup wakeup;
  std::vector<double> latencies;
  std::vector<std::string> faults;
  EvoEkfNode ekf{"ekf", {}, EvoEkfOptions{}, Eigen::Vector3d::Zero(), 0.0};
  EdgeQueue<ImuReading>& imu = feed(ekf.imu, wakeup);
  EdgeQueue<EvoMeasurement>& evo = feed(ekf.evo, wakeup);
  EdgeQueue<double>& landed = feed(ekf.landed, wakeup);
  double t_imu = 0.0;
  void step(double t) {
    for (; t_imu <= t; t_imu += 0.005) {
      ImuReading r;
      r.t = t_imu;
      r.accel = {0.0, 0.0, 9.80665};
      imu.push({t_imu, r});
    }
    clock.advance_to(std::max(clock.now(), t));
    StepContext ctx(clock, {}, latencies, [this](const std::string& w) { faults.push_back(w); });
    ekf.step(ctx);
  }
  void frame(int k, bool segment_start) {
    EvoMeasurement m;
    m.t = k / 30.0;
    m.segment_start = segment_start;
    m.tracking = !segment_start;
    if (!segment_start) {
      vo::VoMotion v;
      v.t_prev = (k - 1) / 30.0;
      v.t = m.t;
      v.translation = {0.5, 0.0, 0.0};
      v.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-8;
      m.motion = v;
    }
    evo.push({m.t, m});
    step(m.t + 0.01);
  }
  void fly(int frames) {
    step(0.3);  // the IMU around the first frame, for the static alignment
    for (int k = 0; k <= frames; ++k) frame(k, k == 0);
  }
};

TEST(EvoEkfNode, AfterTheTouchDownItHoldsTheEstimateAndFusesNothing) {
  Filtered f;
  f.fly(2);  // started, two motions fused
  ASSERT_TRUE(f.ekf.filter().ready());
  StateProbe probe;
  f.ekf.state.link(feed(probe.in, f.wakeup));
  f.landed.push({0.1, 0.1});
  f.step(0.35);
  const std::optional<Stamped<EstimatedState>> down = probe.in.take_latest();
  ASSERT_TRUE(down.has_value());
  for (int k = 3; k <= 15; ++k) f.frame(k, false);
  EXPECT_TRUE(f.ekf.told_landed());
  EXPECT_EQ(f.ekf.after_landing(), 13);
  EXPECT_TRUE(f.faults.empty()) << f.faults.front();
  const std::optional<Stamped<EstimatedState>> last = probe.in.take_latest();
  ASSERT_TRUE(last.has_value());
  EXPECT_EQ(last->value.p_world, down->value.p_world);  // held ...
  EXPECT_EQ(last->value.v_world, Eigen::Vector3d::Zero());
  EXPECT_GT(last->value.t, down->value.t + 0.1);  // ... while its time advances
}

}  // namespace
}  // namespace aploop::robot
