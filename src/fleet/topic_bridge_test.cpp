// Two robot graphs joined by a topic: the producer's graph publishes through
// a TopicPublisherNode, the consumer's graph receives through a
// TopicSubscriberNode; inside each graph the edges stay graph edges. Run
// over the in-process bus and over DDS (two participants), the consumer must
// receive the producer's messages in order.

#include "aploop/fleet/topic_bridge.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <thread>
#include <vector>

#include "aploop/fleet/dds_transport.hpp"
#include "aploop/robot/graph.hpp"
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
