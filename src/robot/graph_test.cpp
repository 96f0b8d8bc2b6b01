// The node graph runtime: edge policies, typed connections refused at build
// time, stamps carried end to end, deadlines counted on the simulated clock,
// shutdown on a stop request and a throwing node stopping the graph safely.
// Every run is bounded (testing::within) so a bug fails instead of hanging.

#include "aploop/robot/graph.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "aploop/core/error.hpp"
#include "test_support.hpp"

namespace aploop::robot {
namespace {

using namespace std::chrono_literals;
using testing::within;

// Publishes 0, 1, 2, ... stamped with the clock time, at its rate.
class Counter final : public Node {
 public:
  Counter(std::string name, NodeOptions options) : Node(std::move(name), options) {}
  Output<int>& out = add_output<int>("out");
  std::atomic<int> steps{0};
  int throw_at = -1;                              ///< Step index that throws (-1: never).
  double cost_s = 0.0, cost_every_third_s = 0.0;  ///< Simulated step cost (SimClock).
  SimClock* sim = nullptr;
  void step(StepContext& ctx) override {
    const int k = steps++;
    if (k == throw_at) throw std::runtime_error("sensor went away");
    out.publish(ctx.clock.now(), k);
    if (sim) sim->advance_by(k % 3 == 0 ? cost_every_third_s : cost_s);
  }
};

// Passes ints through, keeping the stamp.
class Relay final : public Node {
 public:
  explicit Relay(std::string name) : Node(std::move(name), {}) {}
  Input<int>& in = add_input<int>("in");
  Output<int>& out = add_output<int>("out");
  void step(StepContext&) override {
    while (auto m = in.take()) out.publish(*m);
  }
};

// Records what arrives.
class Sink final : public Node {
 public:
  explicit Sink(std::string name) : Node(std::move(name), {}) {}
  Input<int>& in = add_input<int>("in");
  std::mutex mutex;
  std::vector<Stamped<int>> got;
  std::size_t stop_after = 0;  ///< Requests `stop` after this many (0: never).
  std::stop_source* stop = nullptr;
  void step(StepContext& ctx) override {
    while (auto m = in.take()) {
      ctx.record_latency(m->stamp);
      std::lock_guard lock(mutex);
      got.push_back(*m);
      if (stop && got.size() == stop_after) stop->request_stop();
    }
  }
};

class DoubleSink final : public Node {
 public:
  explicit DoubleSink(std::string name) : Node(std::move(name), {}) {}
  Input<double>& in = add_input<double>("in");
  void step(StepContext&) override { in.take(); }
};

TEST(EdgeQueue, FifoKeepsOrderAndCountsDropsOfTheOldest) {
  Wakeup wakeup;
  EdgeQueue<int> q(EdgePolicy::fifo(3), wakeup);
  for (int i = 0; i < 5; ++i) q.push({double(i), i});
  EXPECT_EQ(q.stats().pushed, 5u);
  EXPECT_EQ(q.stats().dropped, 2u);
  EXPECT_EQ(q.stats().max_depth, 3u);
  for (int expected : {2, 3, 4}) {
    auto m = q.pop();
    ASSERT_TRUE(m);
    EXPECT_EQ(m->value, expected);
    EXPECT_EQ(m->stamp, double(expected));
  }
  EXPECT_FALSE(q.pop());
}

TEST(EdgeQueue, LatestOnlyKeepsTheNewest) {
  Wakeup wakeup;
  EdgeQueue<int> q(EdgePolicy::latest(), wakeup);
  for (int i = 0; i < 4; ++i) q.push({double(i), i});
  EXPECT_EQ(q.stats().dropped, 3u);
  auto m = q.pop();
  ASSERT_TRUE(m);
  EXPECT_EQ(m->value, 3);
  EXPECT_FALSE(q.pop());
}

TEST(EdgePolicy, ValidatesCapacityAndParsesKinds) {
  EXPECT_EQ(EdgePolicy::fifo(0).validate(),
            "edge.capacity = 0: must be in [1, 1048576] for a fifo edge");
  EXPECT_EQ(EdgePolicy::latest().validate(), "");
  EXPECT_EQ(EdgePolicy::parse_kind("latest"), EdgePolicy::Kind::kLatest);
  EXPECT_EQ(EdgePolicy::parse_kind("fifo"), EdgePolicy::Kind::kFifo);
  EXPECT_THROW(EdgePolicy::parse_kind("lifo"), Error);
}

std::string connect_error(Graph& g, std::string_view from, std::string_view to,
                          EdgePolicy policy = EdgePolicy::fifo(4)) {
  try {
    g.connect(from, to, policy);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Graph, RefusesBadConnectionsWithOneLineNamingTheEdge) {
  Graph g(std::make_shared<SimClock>());
  g.add(std::make_unique<Counter>("imu", NodeOptions{100, 0}));
  g.add(std::make_unique<Sink>("log"));
  g.add(std::make_unique<DoubleSink>("gauge"));
  EXPECT_EQ(connect_error(g, "imu.out", "gauge.in"),
            "graph: edge imu.out -> gauge.in: port type mismatch: output carries int, input "
            "expects double");
  EXPECT_EQ(connect_error(g, "cam.out", "log.in"),
            "graph: edge cam.out -> log.in: unknown node 'cam'");
  EXPECT_EQ(connect_error(g, "imu.image", "log.in"),
            "graph: edge imu.image -> log.in: node 'imu' has no output 'image'");
  EXPECT_EQ(connect_error(g, "imu.out", "log.pose"),
            "graph: edge imu.out -> log.pose: node 'log' has no input 'pose'");
  EXPECT_EQ(connect_error(g, "imu", "log.in"),
            "graph: edge imu -> log.in: 'imu' must be <node>.<port>");
  EXPECT_EQ(connect_error(g, "imu.out", "log.in", EdgePolicy::fifo(0)),
            "graph: edge imu.out -> log.in.capacity = 0: must be in [1, 1048576] for a fifo edge");
  EXPECT_EQ(connect_error(g, "imu.out", "log.in"), "");
  EXPECT_EQ(connect_error(g, "imu.out", "log.in"),
            "graph: edge imu.out -> log.in: input log.in is already fed");
  EXPECT_THROW(g.add(std::make_unique<Sink>("log")), Error);
}

TEST(Graph, RefusesACycleUnlessAnEdgeIsFeedback) {
  Graph g(std::make_shared<SimClock>());
  g.add(std::make_unique<Relay>("a"));
  g.add(std::make_unique<Relay>("b"));
  g.add(std::make_unique<Relay>("c"));
  g.connect("a.out", "b.in", EdgePolicy::fifo(4));
  g.connect("b.out", "c.in", EdgePolicy::fifo(4));
  EXPECT_EQ(connect_error(g, "c.out", "a.in"),
            "graph: edge c.out -> a.in closes the cycle a -> b -> c -> a (mark one edge "
            "`feedback` if the loop is intended)");
  EdgePolicy feedback = EdgePolicy::latest();
  feedback.feedback = true;
  EXPECT_EQ(connect_error(g, "c.out", "a.in", feedback), "");
  EXPECT_NE(g.dot().find("\"c\" -> \"a\" [label=\"out -> in\\nlatest\", style=dashed]"),
            std::string::npos)
      << g.dot();
}

TEST(NodeOptions, ValidateSchedulingFields) {
  EXPECT_EQ((NodeOptions{100, 0.0025, 80, 0}.validate()), "");
  EXPECT_EQ((NodeOptions{100, 0, 100, -1}.validate()),
            "node.realtime_priority = 100: must be in [0, 99]");
  EXPECT_EQ((NodeOptions{100, 0, 0, -2}.validate()), "node.cpu = -2: must be in [-1, 1023]");
  EXPECT_EQ((NodeOptions{100, 0, 0, -1, -10}.validate()), "");
  EXPECT_EQ((NodeOptions{100, 0, 0, -1, -21}.validate()), "node.nice = -21: must be in [-20, 19]");
}

TEST(Graph, RefusesANodeThatNeverRuns) {
  Graph g(std::make_shared<SimClock>());
  class Idle final : public Node {
   public:
    Idle() : Node("idle", {}) {}
    void step(StepContext&) override {}
  };
  g.add(std::make_unique<Idle>());
  EXPECT_THROW(g.run({1.0}), Error);
}

// source (lockstep simulated clock) -> relay -> sink over FIFO edges: every
// message arrives, in order, with the source's stamp. The sink ends the run
// when it has ten messages, so no reactive node is cut off mid-way.
TEST(Graph, CarriesStampsEndToEndThroughFifoEdges) {
  auto clock = std::make_shared<SimClock>();
  Graph g(clock);
  g.add(std::make_unique<Counter>("src", NodeOptions{10, 0}));
  g.add(std::make_unique<Relay>("relay"));
  auto& sink = g.add(std::make_unique<Sink>("sink"));
  std::stop_source stop;
  sink.stop_after = 10;
  sink.stop = &stop;
  g.connect("src.out", "relay.in", EdgePolicy::fifo(1024));
  g.connect("relay.out", "sink.in", EdgePolicy::fifo(1024));
  // Lockstep: time moves when the source sleeps (run() without a duration
  // waits for the stop, not on the clock).
  testing::Lockstep driver(*clock, 1);
  const RunSummary s = within(30s, "graph run", [&] { return g.run({}, stop.get_token()); });
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.stop_reason, "stop requested");
  std::lock_guard lock(sink.mutex);
  ASSERT_GE(sink.got.size(), 10u);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(sink.got[i].value, i);
    EXPECT_NEAR(sink.got[i].stamp, 0.1 * i, 1e-9);
  }
  for (const EdgeSummary& e : s.edges) EXPECT_EQ(e.stats.dropped, 0u) << e.from;
  // The sink recorded how old each stamp was when it arrived.
  EXPECT_GE(s.nodes[2].latencies_s.size(), 10u);
}

// RunOptions::lockstep: run() drives the SimClock itself. Two periodic
// sources at different rates and a reactive chain: every period is stepped
// exactly once and every message reaches the sink before time moves on
// (stamp == arrival time), however loaded the machine is.
TEST(Graph, LockstepRunStepsEveryPeriodAndDeliversBeforeTimeMoves) {
  auto clock = std::make_shared<SimClock>();
  Graph g(clock);
  g.add(std::make_unique<Counter>("fast", NodeOptions{200, 0}));
  g.add(std::make_unique<Counter>("slow", NodeOptions{30, 0}));
  g.add(std::make_unique<Relay>("relay"));
  auto& sink = g.add(std::make_unique<Sink>("sink"));
  g.connect("fast.out", "relay.in", EdgePolicy::fifo(4));
  g.connect("relay.out", "sink.in", EdgePolicy::fifo(4));
  const RunSummary s = within(60s, "lockstep run", [&] { return g.run({2.0025, true}); });
  EXPECT_TRUE(s.lockstep);
  EXPECT_EQ(s.stop_reason, "duration");
  EXPECT_NEAR(s.end_time, 2.0025, 1e-9);  // between two ticks: no race with the end
  ASSERT_EQ(s.nodes.size(), 4u);
  EXPECT_EQ(s.nodes[0].steps, 401u);  // t = 0, 0.005, ..., 2.0
  EXPECT_EQ(s.nodes[1].steps, 61u);
  std::lock_guard lock(sink.mutex);
  ASSERT_EQ(sink.got.size(), 401u);
  for (const EdgeSummary& e : s.edges) EXPECT_EQ(e.stats.dropped, 0u) << e.from;
  for (const double age : s.nodes[3].latencies_s) EXPECT_EQ(age, 0.0);
}

// Records, per step, which of its two inputs had a message ("a", "b", "ab").
class TwoInputs final : public Node {
 public:
  explicit TwoInputs(std::string name) : Node(std::move(name), {}) {}
  Input<int>& a = add_input<int>("a");
  Input<int>& b = add_input<int>("b");
  std::mutex mutex;
  std::string seen;
  void step(StepContext&) override {
    std::string got;
    while (a.take()) got += 'a';
    while (b.take()) got += 'b';
    std::lock_guard lock(mutex);
    seen += got + ' ';
  }
};

// The events of one instant happen one after the other, in node order: two
// sources due at the same times, each message handled by the reactive node
// before the second source steps. With every due node woken at once, the
// two raced (both messages in one step, or b first) and lockstep runs of
// the FlyPi differed from run to run.
TEST(Graph, LockstepStepsTheNodesOfOneInstantInNodeOrder) {
  auto clock = std::make_shared<SimClock>();
  Graph g(clock);
  g.add(std::make_unique<Counter>("first", NodeOptions{100, 0}));
  g.add(std::make_unique<Counter>("second", NodeOptions{100, 0}));
  auto& both = g.add(std::make_unique<TwoInputs>("both"));
  g.connect("first.out", "both.a", EdgePolicy::fifo(8));
  g.connect("second.out", "both.b", EdgePolicy::fifo(8));
  within(60s, "lockstep run", [&] { return g.run({0.995, true}); });
  std::string expected;
  for (int k = 0; k < 100; ++k) expected += "a b ";
  std::lock_guard lock(both.mutex);
  EXPECT_EQ(both.seen, expected);
}

TEST(Graph, LockstepNeedsASimulatedClockAndADuration) {
  Graph steady(std::make_shared<SteadyClock>());
  steady.add(std::make_unique<Counter>("src", NodeOptions{10, 0}));
  EXPECT_NE(testing::error_of([&] {
              steady.run({1.0, true});
            }).find("needs a simulated clock"),
            std::string::npos);
  Graph sim(std::make_shared<SimClock>());
  sim.add(std::make_unique<Counter>("src", NodeOptions{10, 0}));
  EXPECT_NE(testing::error_of([&] {
              sim.run({0.0, true});
            }).find("lockstep needs a duration_s > 0"),
            std::string::npos);
}

// Deadlines on the simulated clock: every third step "costs" 80 ms against a
// 50 ms deadline, the others 10 ms; exactly those steps are counted.
TEST(Graph, CountsDeadlineMissesOnTheSimulatedClock) {
  auto clock = std::make_shared<SimClock>();
  Graph g(clock);
  auto& src = g.add(std::make_unique<Counter>("rate_loop", NodeOptions{10, 0.05}));
  src.sim = clock.get();
  src.cost_s = 0.01;
  src.cost_every_third_s = 0.08;
  testing::Lockstep driver(*clock, 2);
  const RunSummary s = within(30s, "graph run", [&] { return g.run({0.95}); });
  ASSERT_EQ(s.nodes.size(), 1u);
  EXPECT_EQ(s.nodes[0].steps, 10u);
  EXPECT_EQ(s.nodes[0].deadline_misses, 4u);  // steps 0, 3, 6, 9
  EXPECT_NEAR(s.nodes[0].max_step_s, 0.08, 1e-9);
}

// A step that takes longer than a whole period is a miss, and the schedule
// restarts from now rather than bursting.
TEST(Graph, CountsAWholeLostPeriod) {
  auto clock = std::make_shared<SimClock>();
  Graph g(clock);
  auto& src = g.add(std::make_unique<Counter>("slow", NodeOptions{10, 0}));
  src.sim = clock.get();
  src.cost_s = 0.0;
  src.cost_every_third_s = 0.25;  // step 0 and 3 overrun 2.5 periods
  testing::Lockstep driver(*clock, 2);
  const RunSummary s = within(30s, "graph run", [&] { return g.run({0.75}); });
  // Steps at t = 0 (to 0.25: lost), 0.25, 0.35, 0.45 (to 0.7: lost), 0.7;
  // the next tick, 0.8, is after the end of the run at 0.75.
  EXPECT_EQ(s.nodes[0].steps, 5u);
  EXPECT_EQ(s.nodes[0].deadline_misses, 2u);
}

TEST(Graph, StopsOnRequestWithoutHanging) {
  Graph g(std::make_shared<SteadyClock>());
  auto& src = g.add(std::make_unique<Counter>("src", NodeOptions{200, 0}));
  g.add(std::make_unique<Sink>("sink"));
  g.connect("src.out", "sink.in", EdgePolicy::latest());
  std::atomic<int> safe{0};
  g.on_safe_state("motors", [&] { ++safe; });
  std::stop_source stop;
  std::thread stopper([&] {
    while (src.steps.load() < 5) std::this_thread::sleep_for(1ms);
    stop.request_stop();  // as SIGINT does in the CLI
  });
  const RunSummary s = within(30s, "graph run", [&] { return g.run({}, stop.get_token()); });
  stopper.join();
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.stop_reason, "stop requested");
  EXPECT_EQ(safe.load(), 1);  // after the threads returned
  EXPECT_GE(s.nodes[0].steps, 5u);
  EXPECT_THROW(g.run({}), Error);  // a graph runs once
}

TEST(Graph, AThrowingNodeIsReportedAndStopsTheGraphSafely) {
  Graph g(std::make_shared<SteadyClock>());
  auto& src = g.add(std::make_unique<Counter>("imu", NodeOptions{500, 0}));
  src.throw_at = 3;
  g.add(std::make_unique<Sink>("sink"));
  g.connect("imu.out", "sink.in", EdgePolicy::fifo(8));
  std::atomic<int> safe{0};
  g.on_safe_state("motors", [&] { ++safe; });
  g.on_safe_state("broken", [] { throw std::runtime_error("bus\ngone"); });
  // No duration: only the fault can end this run.
  const RunSummary s = within(30s, "graph run", [&] { return g.run({}); });
  EXPECT_EQ(s.stop_reason, "fault");
  ASSERT_GE(s.faults.size(), 1u);
  EXPECT_EQ(s.faults[0].source, "imu");
  EXPECT_EQ(s.faults[0].what, "sensor went away");
  // Once at the fault, once after the threads returned.
  EXPECT_EQ(safe.load(), 2);
  bool broken_reported = false;
  for (const Fault& f : s.faults)
    broken_reported |= f.source == "safe-state broken" && f.what == "bus gone";
  EXPECT_TRUE(broken_reported);
  EXPECT_EQ(s.nodes[0].steps, 3u);
}

TEST(Graph, AHandledFaultIsCountedAndTheGraphGoesOn) {
  auto clock = std::make_shared<SimClock>();
  Graph g(clock);
  class Degrading final : public Node {
   public:
    Degrading() : Node("estimator", {10, 0}) {}
    int steps = 0;
    void step(StepContext& ctx) override {
      if (++steps == 3) ctx.report_fault("fixes lost: landing");
    }
  };
  auto& n = g.add(std::make_unique<Degrading>());
  testing::Lockstep driver(*clock, 2);
  const RunSummary s = within(30s, "graph run", [&] { return g.run({0.95}); });
  EXPECT_EQ(n.steps, 10);  // not stopped by the handled fault
  EXPECT_EQ(s.stop_reason, "duration");
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_FALSE(s.faults[0].fatal);
  EXPECT_EQ(s.faults[0].source, "estimator");
  EXPECT_EQ(s.faults[0].what, "fixes lost: landing");
  EXPECT_FALSE(s.ok());
}

TEST(Graph, LatestOnlyEdgeNeverBacklogs) {
  // A fast source into a sink that is slow on the simulated clock: with a
  // latest-only edge the queue never holds more than one frame.
  auto clock = std::make_shared<SimClock>();
  Graph g(clock);
  g.add(std::make_unique<Counter>("camera", NodeOptions{100, 0}));
  g.add(std::make_unique<Sink>("vo"));
  g.connect("camera.out", "vo.in", EdgePolicy::latest());
  testing::Lockstep driver(*clock, 2);
  const RunSummary s = within(30s, "graph run", [&] { return g.run({0.495}); });
  ASSERT_EQ(s.edges.size(), 1u);
  EXPECT_LE(s.edges[0].stats.max_depth, 1u);
  EXPECT_EQ(s.edges[0].stats.pushed, 50u);  // t = 0, 0.01, ..., 0.49
}

}  // namespace
}  // namespace aploop::robot
