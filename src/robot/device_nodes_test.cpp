// Device nodes in a graph: an IMU that starts returning NaN, or stops, is a
// handled fault, reported once with its cause; the IMU is lost for good and
// nothing after it is published (the controller's IMU-loss landing is the
// reaction: fault_flight_test.cpp).

#include "aploop/robot/device_nodes.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "aploop/robot/graph.hpp"
#include "test_support.hpp"

namespace aploop::robot {
namespace {

using namespace std::chrono_literals;

// One sample per read, stamped with the clock; NaN from sample `nan_at`,
// nothing from sample `stop_at` on.
class ScriptedImu final : public Imu {
 public:
  ScriptedImu(const Clock& clock, int nan_at, int stop_at)
      : clock_(clock), nan_at_(nan_at), stop_at_(stop_at) {}
  std::vector<ImuReading> read() override {
    if (k_ >= stop_at_) return {};
    ImuReading r;
    r.t = clock_.now();
    r.accel.z() = k_++ >= nan_at_ ? std::numeric_limits<double>::quiet_NaN() : 9.81;
    return {r};
  }
  [[nodiscard]] double rate_hz() const override { return 100; }
  [[nodiscard]] std::string describe() const override { return "scripted IMU"; }

 private:
  const Clock& clock_;
  int nan_at_, stop_at_, k_ = 0;
};

// Counts the samples that reach a consumer.
class SampleCounter final : public Node {
 public:
  SampleCounter() : Node("counter", {}) {}
  void step(StepContext&) override {
    while (auto m = in.take()) {
      ++count;
      finite = finite && m->value.accel.allFinite();
    }
  }
  Input<ImuReading>& in = add_input<ImuReading>("imu");
  int count = 0;
  bool finite = true;
};

struct ImuRun {
  RunSummary summary;
  int delivered = 0;
  bool finite = true;
};

ImuRun run_imu(int nan_at, int stop_at) {
  auto clock = std::make_shared<SimClock>();
  Graph g(clock);
  auto imu = std::make_shared<ScriptedImu>(*clock, nan_at, stop_at);
  g.add(std::make_unique<ImuNode>("imu_reader", NodeOptions{100, 0}, imu, 0.05));
  auto& counter = g.add(std::make_unique<SampleCounter>());
  g.connect("imu_reader.imu", "counter.imu", EdgePolicy::fifo(64));
  // The IMU node and run() sleep on the clock; the counter waits on its input.
  testing::Lockstep driver(*clock, 2, [&g] { return g.idle(); });
  ImuRun r;
  r.summary = testing::within(30s, "graph run", [&] { return g.run({0.5}); });
  r.delivered = counter.count;
  r.finite = counter.finite;
  return r;
}

TEST(ImuNode, ANonFiniteSampleIsAHandledFaultAndNothingMoreIsPublished) {
  const ImuRun r = run_imu(5, 1000);
  EXPECT_EQ(r.summary.stop_reason, "duration");  // handled: the graph goes on
  ASSERT_EQ(r.summary.faults.size(), 1u);        // reported once
  EXPECT_EQ(r.summary.faults[0].what, "scripted IMU: non-finite sample at t = 0.05 s: IMU lost");
  EXPECT_FALSE(r.summary.faults[0].fatal);
  EXPECT_EQ(r.delivered, 5);  // the samples before it, never the NaN or anything after
  EXPECT_TRUE(r.finite);
}

TEST(ImuNode, AnImuThatStopsIsAHandledFault) {
  const ImuRun r = run_imu(1000, 3);
  ASSERT_EQ(r.summary.faults.size(), 1u);
  EXPECT_EQ(r.summary.faults[0].source, "imu_reader");
  EXPECT_NE(r.summary.faults[0].what.find("scripted IMU: no sample for 0.0"), std::string::npos)
      << r.summary.faults[0].what;
  EXPECT_NE(r.summary.faults[0].what.find(" s (stopped): IMU lost"), std::string::npos);
  EXPECT_FALSE(r.summary.faults[0].fatal);
  EXPECT_EQ(r.delivered, 3);
}

// Publishes one pose per step with the stamps it is given.
class StampSource final : public Node {
 public:
  explicit StampSource(std::vector<double> stamps)
      : Node("source", NodeOptions{10, 0}), stamps_(std::move(stamps)) {}
  Output<Pose>& out = add_output<Pose>("pose");
  void step(StepContext&) override {
    if (k_ < stamps_.size()) out.publish(stamps_[k_++], Pose::Identity());
  }

 private:
  std::vector<double> stamps_;
  std::size_t k_ = 0;
};

// TUM files carry 9 decimals: two stamps less than 1 ns apart (sums of
// different periods in a lockstep run) are one instant, kept once, so
// `aploop eval` does not refuse the file ("timestamps must increase").
TEST(TrajectoryRecorder, KeepsOnePosePerNanosecondAndDropsOlderStamps) {
  auto clock = std::make_shared<SimClock>();
  Graph g(clock);
  const double a = 20 * 0.005;  // not exactly 0.1
  g.add(std::make_unique<StampSource>(std::vector<double>{0.1, a + 2e-16, 0.05, 0.1 + 2e-9}));
  auto& rec = g.add(std::make_unique<TrajectoryRecorder>("rec"));
  g.connect("source.pose", "rec.pose", EdgePolicy::fifo(8));
  testing::within(30s, "lockstep run", [&] { return g.run({0.55, true}); });
  const eval::Trajectory t = rec.trajectory();
  ASSERT_EQ(t.stamps.size(), 2u);
  EXPECT_EQ(t.stamps[0], 0.1);
  EXPECT_EQ(t.stamps[1], 0.1 + 2e-9);
}

}  // namespace
}  // namespace aploop::robot
