#include "aploop/fleet/merge_node.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <random>
#include <thread>

#include "aploop/fleet/dds_transport.hpp"
#include "aploop/fleet/keyframe_msg.hpp"
#include "transport_test_support.hpp"

namespace aploop::fleet {
namespace {

// A valid keyframe that matches nothing (random descriptors, no depths): the
// node's bookkeeping, not the merge, is under test here.
msg::Keyframe keyframe(const std::string& robot, std::uint64_t session, std::uint64_t id) {
  Keyframe kf;
  kf.robot = robot;
  kf.session = session;
  kf.id = id;
  kf.stamp = 1.0 + static_cast<double>(id);
  kf.T_odom_body.translation() = Eigen::Vector3d(0.3 * static_cast<double>(id), 0, 0);
  std::mt19937 rng(static_cast<unsigned>(id * 13 + session));
  for (int i = 0; i < 5; ++i) {
    KeyframeFeature f;
    f.bearing = Eigen::Vector3d(1, 0.1 * i, 0).normalized();
    for (auto& b : f.descriptor) b = static_cast<std::uint8_t>(rng());
    kf.features.push_back(f);
  }
  return to_message(kf);
}

std::unique_ptr<Transport> dds() {
  DdsOptions o;
  o.domain = testing::test_domain();
  return make_dds_transport(o);
}

// Robot names unique to this test process (tests of other processes may share the domain).
std::string robot_name(const std::string& base) { return base + "_" + std::to_string(::getpid()); }

// Polls `node` until `done` or 10 s.
template <class F>
void poll_until(MergeNode& node, double& now, F done) {
  for (int i = 0; i < 1000 && !done(); ++i) {
    node.poll(now);
    now += 0.01;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

TEST(MergeNode, FindsRobotsByDiscoveryAndNumbersTheirSessions) {
  auto bus = make_in_process_transport();
  MergeNode node(*bus);
  const std::string r = robot_name("wheelpi1");
  auto pub = bus->advertise<msg::Keyframe>(keyframe_topic(r), keyframe_qos());
  double now = 0;
  node.poll(now);  // discovers the topic and subscribes
  ASSERT_EQ(node.robots().size(), 1u);
  for (std::uint64_t id = 0; id < 3; ++id) pub.publish(keyframe(r, 42, id));
  pub.publish(keyframe(r, 43, 0));              // the robot's odometry restarted: its next session
  pub.publish(keyframe("someone_else", 1, 0));  // names another robot on r's topic
  poll_until(node, now, [&] { return node.merger().counters().keyframes >= 4; });
  const auto robots = node.robots();
  EXPECT_EQ(robots[0].keyframes, 4u);
  EXPECT_EQ(robots[0].mismatched, 1u);
  const auto sessions = node.sessions();
  ASSERT_EQ(sessions.size(), 2u);
  EXPECT_EQ(sessions[0].key, (SessionKey{r, 1}));
  EXPECT_EQ(sessions[0].source_session, 42u);
  EXPECT_EQ(sessions[1].key, (SessionKey{r, 2}));
  EXPECT_EQ(sessions[1].source_session, 43u);
  EXPECT_NE(node.summary_json(now).find("\"source_session\": 43"), std::string::npos);
}

TEST(MergeNode, ASecondLiveSenderOfTheSameRobotIsCountedLoggedOnceAndIgnored) {
  auto node_side = dds();
  auto first = dds();
  auto second = dds();
  MergeNodeOptions o;
  o.takeover_silence_s = 60;  // both stay live: never a takeover here
  MergeNode node(*node_side, o);
  const std::string r = robot_name("flypi");
  node.watch(r);
  auto pub1 = first->advertise<msg::Keyframe>(keyframe_topic(r), keyframe_qos());
  auto pub2 = second->advertise<msg::Keyframe>(keyframe_topic(r), keyframe_qos());
  ASSERT_TRUE(pub1.wait_for_matched(1, 5.0));
  ASSERT_TRUE(pub2.wait_for_matched(1, 5.0));
  double now = 0;
  pub1.publish(keyframe(r, 1, 0));
  poll_until(node, now, [&] { return node.merger().counters().keyframes >= 1; });
  for (std::uint64_t id = 0; id < 4; ++id) pub2.publish(keyframe(r, 7, id));  // the impostor
  pub1.publish(keyframe(r, 1, 1));
  poll_until(node, now, [&] {
    return node.robots()[0].duplicate_samples >= 4 && node.merger().counters().keyframes >= 2;
  });
  const MergeNodeRobot s = node.robots()[0];
  EXPECT_EQ(s.keyframes, 2u);
  EXPECT_EQ(s.duplicate_samples, 4u);
  ASSERT_EQ(s.duplicate_senders.size(), 1u);
  EXPECT_NE(s.duplicate_senders[0], s.owner);
  EXPECT_EQ(s.senders.size(), 1u);
  EXPECT_EQ(s.takeovers, 0u);
  EXPECT_EQ(node.sessions().size(), 1u);
}

TEST(MergeNode, ARestartedRobotTakesItsNameOverAndIsANewSession) {
  auto node_side = dds();
  MergeNode node(*node_side);
  const std::string r = robot_name("wheelpi2");
  node.watch(r);
  double now = 0;
  {
    auto before = dds();
    auto pub = before->advertise<msg::Keyframe>(keyframe_topic(r), keyframe_qos());
    ASSERT_TRUE(pub.wait_for_matched(1, 5.0));
    for (std::uint64_t id = 0; id < 3; ++id) pub.publish(keyframe(r, 1, id));
    poll_until(node, now, [&] { return node.merger().counters().keyframes >= 3; });
    ASSERT_EQ(node.merger().counters().keyframes, 3u);
  }  // the process ends: its participant leaves the domain
  auto after = dds();
  auto pub = after->advertise<msg::Keyframe>(keyframe_topic(r), keyframe_qos());
  ASSERT_TRUE(pub.wait_for_matched(1, 5.0));
  // Same session id, keyframe ids from 0 again: the merger must not see repeats.
  for (std::uint64_t id = 0; id < 3; ++id) pub.publish(keyframe(r, 1, id));
  poll_until(node, now, [&] { return node.merger().counters().keyframes >= 6; });
  const MergeNodeRobot s = node.robots()[0];
  EXPECT_EQ(s.keyframes, 6u);
  EXPECT_EQ(s.takeovers, 1u);
  EXPECT_EQ(s.senders.size(), 2u);
  EXPECT_EQ(s.duplicate_samples, 0u);
  EXPECT_EQ(node.merger().counters().duplicates, 0u);
  ASSERT_EQ(node.sessions().size(), 2u);
  EXPECT_NE(node.sessions()[0].sender, node.sessions()[1].sender);
}

TEST(MergeNode, AMergingNodeThatStartsLateGetsTheKeyframesSentBefore) {
  auto robot_side = dds();
  const std::string r = robot_name("wheelpi3");
  auto pub = robot_side->advertise<msg::Keyframe>(keyframe_topic(r), keyframe_qos());
  for (std::uint64_t id = 0; id < 5; ++id) pub.publish(keyframe(r, 1, id));
  auto node_side = dds();  // starts after the five were sent
  MergeNode node(*node_side);
  node.watch(r);
  double now = 0;
  poll_until(node, now, [&] { return node.merger().counters().keyframes >= 5; });
  EXPECT_EQ(node.merger().counters().keyframes, 5u);
}

}  // namespace
}  // namespace aploop::fleet
