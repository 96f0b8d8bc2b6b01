// Two robot graphs joined by a topic: the producer's graph publishes through
// a TopicPublisherNode, the consumer's graph receives through a
// TopicSubscriberNode; inside each graph the edges stay graph edges. Run
// over the in-process bus and over DDS (two participants), the consumer must
// receive the producer's messages in order.

#include "aploop/fleet/topic_bridge.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "aploop/fleet/dds_transport.hpp"
#include "aploop/fleet/robot_nodes.hpp"
#include "aploop/robot/clock.hpp"
#include "aploop/robot/graph.hpp"
#include "aploop/robot/robot.hpp"
#include "aploop/robot/sim_world.hpp"
#include "transport_test_support.hpp"

namespace aploop::fleet {
namespace {

// Emits poses with x = 0, 1, 2, ... at its rate.
class PoseSource final : public robot::Node {
 public:
  explicit PoseSource(double rate_hz) : Node("source", {rate_hz}) {}
  robot::Output<msg::PoseStamped>& out = add_output<msg::PoseStamped>("out");
  std::atomic<int> sent{0};
  void step(robot::StepContext& ctx) override {
    msg::PoseStamped p;
    p.header.frame_id = "map";
    p.pose.position.x = sent++;
    out.publish(ctx.clock.now(), p);
  }
};

class PoseSink final : public robot::Node {
 public:
  PoseSink() : Node("sink", {}) {}
  robot::Input<msg::PoseStamped>& in = add_input<msg::PoseStamped>("in");
  std::mutex mutex;
  std::vector<double> xs;
  void step(robot::StepContext&) override {
    while (auto m = in.take()) {
      std::lock_guard lock(mutex);
      xs.push_back(m->value.pose.position.x);
    }
  }
};

class TopicBridge : public ::testing::TestWithParam<bool> {};

TEST_P(TopicBridge, CarriesAGraphEdgeBetweenTwoGraphs) {
  std::unique_ptr<Transport> a, b;
  if (GetParam()) {
    DdsOptions o;
    o.domain = testing::test_domain();
    o.transport.robot = "wheelpi1";
    a = make_dds_transport(o);
    b = make_dds_transport(o);
  } else {
    a = make_in_process_transport({"wheelpi1"});
  }
  Transport& tb = b ? *b : *a;
  const std::string topic = testing::test_namespace() + "/pose";

  robot::Graph producer(std::make_shared<robot::SteadyClock>());
  auto& source = producer.add(std::make_unique<PoseSource>(200.0));
  auto& out = producer.add(std::make_unique<TopicPublisherNode<msg::PoseStamped>>(
      "pose_out", robot::NodeOptions{}, *a, topic));
  producer.connect("source.out", "pose_out.in", robot::EdgePolicy::fifo(16));

  robot::Graph consumer(std::make_shared<robot::SteadyClock>());
  auto& in = consumer.add(std::make_unique<TopicSubscriberNode<msg::PoseStamped>>(
      "pose_in", robot::NodeOptions{500.0}, tb, topic));
  auto& sink = consumer.add(std::make_unique<PoseSink>());
  consumer.connect("pose_in.out", "sink.in", robot::EdgePolicy::fifo(64));
  EXPECT_EQ(in.kind(), "topic_sub " + topic);
  ASSERT_TRUE(out.publisher().wait_for_matched(1, 5.0));

  std::thread consuming([&] { consumer.run({0.6}); });
  const robot::RunSummary ran = producer.run({0.3});
  consuming.join();
  ASSERT_TRUE(ran.ok());

  std::lock_guard lock(sink.mutex);
  const int sent = source.sent.load();
  ASSERT_GT(sent, 10);
  // Reliable and in order: exactly 0 .. sent-1 arrived.
  ASSERT_EQ(sink.xs.size(), static_cast<std::size_t>(sent));
  for (int i = 0; i < sent; ++i) EXPECT_EQ(sink.xs[i], i);
}

INSTANTIATE_TEST_SUITE_P(Fleet, TopicBridge, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "dds" : "in_process"; });

}  // namespace
}  // namespace aploop::fleet

namespace aploop::fleet {
namespace {

// A robot file that relays a pose topic through its graph with the fleet's
// node types: ros_subscribe -> trajectory recorder, and -> ros_publish.
TEST(RobotFileNodes, RelayPosesBetweenTopics) {
  auto bus = make_in_process_transport();
  robot::BuildOptions o{std::make_shared<robot::SteadyClock>(), nullptr, {}, {}};
  add_node_types(o.node_types, [&]() -> Transport& { return *bus; });
  auto r = robot::Robot::build(R"(format: aploop-robot 1
name: relay
devices: {}
nodes:
  in: {type: ros_subscribe, message: pose, topic: /leader/pose, rate_hz: 200}
  out: {type: ros_publish, message: pose, topic: pose, frame_id: map}
  log: {type: trajectory}
connections:
  - {from: in.out, to: out.in, policy: fifo, capacity: 64}
  - {from: in.out, to: log.pose, policy: fifo, capacity: 64}
)",
                               "relay.yaml", o);
  auto sub = bus->subscribe<msg::PoseStamped>("/relay/pose");
  auto pub = bus->advertise<msg::PoseStamped>("/leader/pose");
  std::jthread runner([&](std::stop_token stop) { r->graph().run({1.0}, stop); });
  std::vector<msg::PoseStamped> got;
  for (int i = 0; i < 10; ++i) {
    msg::PoseStamped p;
    p.pose.position.x = i;
    pub.publish(p);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (int i = 0; i < 50 && got.size() < 10; ++i) {
    sub.wait(0.05);
    for (auto& m : sub.take()) got.push_back(m);
  }
  runner.request_stop();
  runner.join();
  ASSERT_EQ(got.size(), 10u);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(got[static_cast<std::size_t>(i)].pose.position.x, i);
    EXPECT_EQ(got[static_cast<std::size_t>(i)].header.frame_id, "map");
  }
  ASSERT_EQ(r->recorders().size(), 1u);
}

TEST(RobotFileNodes, ReportBadParametersWithTheOtherProblems) {
  robot::BuildOptions o{std::make_shared<robot::SteadyClock>(), nullptr, {}, {}};
  bool opened = false;
  auto bus = make_in_process_transport();
  add_node_types(o.node_types, [&]() -> Transport& {
    opened = true;
    return *bus;
  });
  try {
    (void)robot::Robot::build(R"(format: aploop-robot 1
name: bad
devices: {}
nodes:
  a: {type: ros_subscribe, message: pose, topic: /x}
  b: {type: ros_publish, message: lidar, topic: y}
  c: {type: ros_publish, message: pose, topic: a//b}
  d: {type: ros_publish, message: pose, topic: z, qos: fast}
connections: []
)",
                              "bad.yaml", o);
    FAIL() << "accepted";
  } catch (const Error& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("rate_hz"), std::string::npos) << w;
    EXPECT_NE(w.find("'lidar' is not one of: pose, imu"), std::string::npos) << w;
    EXPECT_NE(w.find("must not contain"), std::string::npos) << w;
    EXPECT_NE(w.find("fast"), std::string::npos) << w;
  }
  EXPECT_FALSE(opened);  // nothing built: no transport opened
}

// The shipped simulated robots build completely once the fleet's node types
// are known (every device answers, every node is built, every edge typed).
TEST(RobotFileNodes, ShippedSimRobotsBuild) {
  const std::filesystem::path dir = std::filesystem::path(APLOOP_SOURCE_DIR) / "robots";
  const robot::SimWorld office("office", sim::Preset::kShort);
  auto bus = make_in_process_transport();
  for (const char* name : {"flypi-sim.yaml", "wheelpi-sim.yaml"}) {
    robot::BuildOptions o{std::make_shared<robot::SteadyClock>(), &office, {}, {}};
    add_node_types(o.node_types, [&]() -> Transport& { return *bus; });
    auto r = robot::Robot::load(dir / name, o);
    EXPECT_TRUE(r->devices().all_ok()) << name;
    EXPECT_EQ(r->graph().size(), r->description().nodes.size()) << name;
  }
}

}  // namespace
}  // namespace aploop::fleet
