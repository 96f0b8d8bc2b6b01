#include "aploop/fleet/robot_nodes.hpp"

#include <algorithm>
#include <chrono>

#include "aploop/fleet/keyframe_msg.hpp"
#include "aploop/fleet/keyframe_producer.hpp"
#include "aploop/fleet/ros2_bag.hpp"
#include "aploop/fleet/ros2_convert.hpp"
#include "aploop/fleet/topic_names.hpp"
#include "aploop/robot/evo_frame.hpp"
#include "aploop/robot/imu.hpp"

namespace aploop::fleet {
namespace {

class PosePublisherNode final : public robot::Node {
 public:
  PosePublisherNode(std::string name, robot::NodeOptions o, Transport& t, const std::string& topic,
                    const Qos& qos, std::string frame)
      : Node(std::move(name), o),
        pub_(t.advertise<msg::PoseStamped>(topic, qos)),
        frame_(std::move(frame)) {}
  [[nodiscard]] std::string kind() const override { return "ros_publish " + pub_.topic(); }
  void step(robot::StepContext&) override {
    while (auto m = in_.take())
      pub_.publish({{to_ros_time(m->stamp), frame_}, to_ros_pose(m->value)});
  }

 private:
  robot::Input<robot::Pose>& in_ = add_input<robot::Pose>("in");
  Publisher<msg::PoseStamped> pub_;
  std::string frame_;
};

class ImuPublisherNode final : public robot::Node {
 public:
  ImuPublisherNode(std::string name, robot::NodeOptions o, Transport& t, const std::string& topic,
                   const Qos& qos, std::string frame)
      : Node(std::move(name), o),
        pub_(t.advertise<msg::Imu>(topic, qos)),
        frame_(std::move(frame)) {}
  [[nodiscard]] std::string kind() const override { return "ros_publish " + pub_.topic(); }
  void step(robot::StepContext&) override {
    while (auto m = in_.take()) {
      msg::Imu imu;
      imu.header = {to_ros_time(m->value.t), frame_};
      imu.orientation_covariance[0] = -1.0;  // no orientation (sensor_msgs/Imu convention)
      imu.angular_velocity = {m->value.gyro.x(), m->value.gyro.y(), m->value.gyro.z()};
      imu.linear_acceleration = {m->value.accel.x(), m->value.accel.y(), m->value.accel.z()};
      pub_.publish(imu);
    }
  }

 private:
  robot::Input<robot::ImuReading>& in_ = add_input<robot::ImuReading>("in");
  Publisher<msg::Imu> pub_;
  std::string frame_;
};

class PoseSubscriberNode final : public robot::Node {
 public:
  PoseSubscriberNode(std::string name, robot::NodeOptions o, Transport& t, const std::string& topic,
                     const Qos& qos)
      : Node(std::move(name), o), sub_(t.subscribe<msg::PoseStamped>(topic, qos)) {}
  [[nodiscard]] std::string kind() const override { return "ros_subscribe " + sub_.topic(); }
  void step(robot::StepContext& ctx) override {
    for (const msg::PoseStamped& m : sub_.take())
      out_.publish(ctx.clock.now(), from_ros_pose(m.pose));
  }

 private:
  robot::Output<robot::Pose>& out_ = add_output<robot::Pose>("out");
  Subscription<msg::PoseStamped> sub_;
};

// EVO's frames -> keyframes (KeyframeProducer: ORB at the tracked pixels)
// -> aploop_msgs/msg/Keyframe on the robot's keyframe topic, reliable. The
// producer is made at the first frame, from the camera that frame names.
// The first session id is the wall-clock time in microseconds, so a
// restarted robot process starts another session.
class KeyframePublisherNode final : public robot::Node {
 public:
  KeyframePublisherNode(std::string name, robot::NodeOptions o, Transport& t, std::string robot,
                        const std::string& topic, const KeyframeProducerOptions& options)
      : Node(std::move(name), o),
        pub_(t.advertise<msg::Keyframe>(topic, keyframe_qos())),
        robot_(std::move(robot)),
        options_(options) {}
  [[nodiscard]] std::string kind() const override { return "keyframe_publish " + pub_.topic(); }
  void step(robot::StepContext&) override {
    while (auto f = in_.take()) {
      const robot::EvoFrame& e = f->value;
      if (!e.camera || !e.camera->model) continue;
      if (!producer_) {
        const auto us = std::chrono::duration_cast<std::chrono::microseconds>(
                            std::chrono::system_clock::now().time_since_epoch())
                            .count();
        producer_ =
            std::make_unique<KeyframeProducer>(robot_, static_cast<std::uint64_t>(us),
                                               *e.camera->model, e.camera->T_body_cam, options_);
      }
      if (auto kf = producer_->add(e.t, e.grey, e.result, e.tracks)) pub_.publish(to_message(*kf));
    }
  }

 private:
  // fifo: a keyframe decision needs every frame's parallax, not the latest only.
  robot::Input<robot::EvoFrame>& in_ = add_input<robot::EvoFrame>("frame");
  Publisher<msg::Keyframe> pub_;
  std::string robot_;
  KeyframeProducerOptions options_;
  std::unique_ptr<KeyframeProducer> producer_;
};

// The parameters every bridge reads: topic (qualified in the robot's
// namespace), message, qos. "" topic when a problem was reported.
struct Bridge {
  std::string topic, message;
  Qos qos;
};

Bridge read_bridge(robot::NodeTypeContext& c, const std::vector<std::string>& messages) {
  Bridge b;
  const std::string topic = c.params.required_text("topic");
  b.message = c.params.required_text("message");
  const std::string qos = c.params.text("qos", "default");
  if (topic.empty() || b.message.empty()) return {};
  try {
    b.topic = qualified_topic(c.robot, topic);
  } catch (const Error& e) {
    c.params.problem("topic", e.what());
  }
  try {
    b.qos = Qos::profile(qos);
  } catch (const Error& e) {
    c.params.problem("qos", e.what());
    b.topic.clear();
  }
  if (std::find(messages.begin(), messages.end(), b.message) == messages.end()) {
    std::string known;
    for (const std::string& m : messages) known += (known.empty() ? "" : ", ") + m;
    c.params.problem("message", "'" + b.message + "' is not one of: " + known);
    b.topic.clear();
  }
  return b;
}

}  // namespace

void add_node_types(std::map<std::string, robot::NodeType>& types,
                    std::function<Transport&()> transport) {
  types["ros_publish"] = [transport](robot::NodeTypeContext& c) {
    const Bridge b = read_bridge(c, {"pose", "imu"});
    const std::string frame = c.params.text("frame_id", b.message == "imu" ? "imu" : "world");
    if (b.topic.empty() || !c.build) return;
    if (b.message == "pose") {
      c.graph.add(std::make_unique<PosePublisherNode>(c.name, c.options, transport(), b.topic,
                                                      b.qos, frame));
    } else {
      c.graph.add(std::make_unique<ImuPublisherNode>(c.name, c.options, transport(), b.topic, b.qos,
                                                     frame));
    }
  };
  types["keyframe_publish"] = [transport](robot::NodeTypeContext& c) {
    KeyframeProducerOptions k;
    const std::string topic = c.params.text("topic", "keyframes");
    k.min_distance = c.params.number("min_distance", k.min_distance);
    k.min_rotation_deg = c.params.number("min_rotation_deg", k.min_rotation_deg);
    k.min_parallax_deg = c.params.number("min_parallax_deg", k.min_parallax_deg);
    std::string name;
    if (const std::string p = k.validate(c.params.owner()); !p.empty()) {
      c.params.problem("", p);
      return;
    }
    if (c.robot.empty()) {
      c.params.problem("", "keyframes need the robot's name (the description's `name`)");
      return;
    }
    try {
      name = qualified_topic(c.robot, topic);
    } catch (const Error& e) {
      c.params.problem("topic", e.what());
      return;
    }
    if (!c.build) return;
    c.graph.add(
        std::make_unique<KeyframePublisherNode>(c.name, c.options, transport(), c.robot, name, k));
  };
  types["ros_subscribe"] = [transport](robot::NodeTypeContext& c) {
    const Bridge b = read_bridge(c, {"pose"});
    if (!(c.options.rate_hz > 0)) {
      c.params.problem("rate_hz", "must be > 0: a subscriber polls its topic at this rate");
      return;
    }
    if (b.topic.empty() || !c.build) return;
    c.graph.add(
        std::make_unique<PoseSubscriberNode>(c.name, c.options, transport(), b.topic, b.qos));
  };
}

}  // namespace aploop::fleet
