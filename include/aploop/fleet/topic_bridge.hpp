#pragma once
// Nodes of the robot graph (robot/graph.hpp) that join it to a transport: an
// edge that stays inside a process is a graph edge (no serialisation); one
// that crosses to another process or robot is a TopicPublisherNode in the
// sending graph and a TopicSubscriberNode in the receiving one, on the same
// ROS 2 topic:
//
//   graph A:  evo.pose -> pose_out.in        (TopicPublisherNode<msg::PoseStamped>)
//   graph B:  pose_in.out -> merger.pose     (TopicSubscriberNode<msg::PoseStamped>)
//
// The robot description's builder (robot_builder.cpp) has a fixed list of
// node types and no registry, so these nodes are created in code; robot
// does not depend on fleet.
//
// Stamps: a message crossing processes leaves its graph's clock behind (the
// other graph may run on another clock), so the subscriber stamps what it
// receives with its own graph's time of arrival. ROS time travels inside
// the message (header.stamp).

#include <string>
#include <string_view>
#include <utility>

#include "aploop/fleet/transport.hpp"
#include "aploop/robot/node.hpp"

namespace aploop::fleet {

/// Publishes every message of its input "in" on `topic` (reactive: steps
/// when a message arrives, or at options.rate_hz draining what is queued).
template <class T>
class TopicPublisherNode final : public robot::Node {
 public:
  TopicPublisherNode(std::string name, robot::NodeOptions options, Transport& transport,
                     std::string_view topic, const Qos& qos = Qos::defaults())
      : Node(std::move(name), options), publisher_(transport.advertise<T>(topic, qos)) {}

  [[nodiscard]] std::string kind() const override { return "topic_pub " + publisher_.topic(); }

  void step(robot::StepContext&) override {
    while (auto m = in_.take()) publisher_.publish(m->value);
  }

  [[nodiscard]] const Publisher<T>& publisher() const { return publisher_; }

 private:
  robot::Input<T>& in_ = add_input<T>("in");
  Publisher<T> publisher_;
};

/// Feeds what arrives on `topic` to its output "out". A graph node must
/// either have an input or a rate, and this one has no input: it polls at
/// options.rate_hz (required > 0), so a sample waits at most one period.
template <class T>
class TopicSubscriberNode final : public robot::Node {
 public:
  TopicSubscriberNode(std::string name, robot::NodeOptions options, Transport& transport,
                      std::string_view topic, const Qos& qos = Qos::defaults())
      : Node(std::move(name), options), subscription_(transport.subscribe<T>(topic, qos)) {}

  [[nodiscard]] std::string kind() const override { return "topic_sub " + subscription_.topic(); }

  void step(robot::StepContext& ctx) override {
    for (T& m : subscription_.take()) out_.publish(ctx.clock.now(), std::move(m));
  }

  [[nodiscard]] const Subscription<T>& subscription() const { return subscription_; }

 private:
  robot::Output<T>& out_ = add_output<T>("out");
  Subscription<T> subscription_;
};

}  // namespace aploop::fleet
