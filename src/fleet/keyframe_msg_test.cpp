#include "aploop/fleet/keyframe_msg.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "aploop/fleet/dds_transport.hpp"
#include "aploop/fleet/transport.hpp"
#include "dds_wire.hpp"
#include "transport_test_support.hpp"

namespace aploop::fleet {
namespace {

Keyframe sample_keyframe(const std::string& robot, std::uint64_t session, std::uint64_t id,
                         int features = 200) {
  std::mt19937 rng(static_cast<unsigned>(id + 7 * session));
  std::normal_distribution<double> n(0, 1);
  Keyframe kf;
  kf.robot = robot;
  kf.session = session;
  kf.id = id;
  kf.stamp = 12.25 + static_cast<double>(id);
  kf.T_odom_body.linear() =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  kf.T_odom_body.translation() = Eigen::Vector3d(1.5, -2, 0.25);
  kf.T_body_cam.translation() = Eigen::Vector3d(0, 0, 0.3);
  for (int i = 0; i < features; ++i) {
    KeyframeFeature f;
    // Named draws in x86-64 GCC's order (the last argument first): a call's
    // argument order is unspecified (docs/development.md, "Raspberry Pi").
    const double bz = n(rng), by = n(rng), bx = n(rng);
    f.bearing = Eigen::Vector3d(bx, by, bz).normalized();
    for (auto& b : f.descriptor) b = static_cast<std::uint8_t>(rng());
    f.rho = i % 3 ? 0.5 + 0.01 * i : 0;
    f.rho_variance = i % 3 ? 1e-3 : 0;
    f.track_id = i;
    kf.features.push_back(f);
  }
  kf.map_points.push_back({4, {1, 2, 3}, 0.05});
  kf.map_points.push_back({9, {-1, 0.5, 2}, 0.1});
  return kf;
}

void expect_same(const Keyframe& a, const Keyframe& b) {
  EXPECT_EQ(a.robot, b.robot);
  EXPECT_EQ(a.session, b.session);
  EXPECT_EQ(a.id, b.id);
  EXPECT_NEAR(a.stamp, b.stamp, 1e-9);
  EXPECT_TRUE(a.T_odom_body.isApprox(b.T_odom_body, 1e-12));
  EXPECT_TRUE(a.T_body_cam.isApprox(b.T_body_cam, 1e-12));
  ASSERT_EQ(a.features.size(), b.features.size());
  for (std::size_t i = 0; i < a.features.size(); ++i) {
    EXPECT_EQ(a.features[i].bearing, b.features[i].bearing);
    EXPECT_EQ(a.features[i].descriptor, b.features[i].descriptor);
    EXPECT_EQ(a.features[i].rho, b.features[i].rho);
    EXPECT_EQ(a.features[i].rho_variance, b.features[i].rho_variance);
    EXPECT_EQ(a.features[i].track_id, b.features[i].track_id);
  }
  ASSERT_EQ(a.map_points.size(), b.map_points.size());
  for (std::size_t i = 0; i < a.map_points.size(); ++i) {
    EXPECT_EQ(a.map_points[i].id, b.map_points[i].id);
    EXPECT_EQ(a.map_points[i].position, b.map_points[i].position);
    EXPECT_EQ(a.map_points[i].sigma, b.map_points[i].sigma);
  }
}

TEST(KeyframeMsg, IsAnAploopTypeWithRos2StyleNames) {
  EXPECT_EQ(ros2_type_name<msg::Keyframe>().dds, "aploop_msgs::msg::dds_::Keyframe_");
  EXPECT_EQ(ros2_type_name<msg::Keyframe>().ros, "aploop_msgs/msg/Keyframe");
  EXPECT_EQ(keyframe_topic("wheelpi1"), "/wheelpi1/keyframes");
  EXPECT_EQ(keyframe_topic_robot("/wheelpi1/keyframes"), "wheelpi1");
  EXPECT_EQ(keyframe_topic_robot("/a/b/keyframes"), "");
  EXPECT_EQ(keyframe_topic_robot("/keyframes"), "");
  EXPECT_EQ(keyframe_topic_robot("/wheelpi1/pose"), "");
}

TEST(KeyframeMsg, ConvertsBothWaysWithoutLoss) {
  const Keyframe kf = sample_keyframe("wheelpi1", 3, 5);
  const msg::Keyframe m = to_message(kf);
  EXPECT_EQ(m.header.frame_id, "wheelpi1/odom");
  EXPECT_EQ(m.header.stamp.sec, 17);
  EXPECT_EQ(m.header.stamp.nanosec, 250'000'000u);
  EXPECT_EQ(msg::message_problem(m), "");
  expect_same(kf, from_message(m));
}

TEST(KeyframeMsg, NamesWhatIsBroken) {
  msg::Keyframe m = to_message(sample_keyframe("wheelpi1", 1, 0, 3));
  m.features[1].bearing.x = NAN;
  EXPECT_NE(msg::message_problem(m).find("feature 1"), std::string::npos)
      << msg::message_problem(m);
  m = to_message(sample_keyframe("wheelpi1", 1, 0, 3));
  m.odom_body.orientation.w = 3;  // not unit: normalising would hide it
  EXPECT_NE(msg::message_problem(m).find("odom_body"), std::string::npos);
  m = to_message(sample_keyframe("wheelpi1", 1, 0, 3));
  m.features[0].rho_variance = -1;
  EXPECT_NE(msg::message_problem(m), "");
}

TEST(KeyframeMsg, IsKeylessAndItsSizeIsWhatCycloneSerialises) {
  const DdsTypeFacts facts = dds_type_facts(typeid(msg::Keyframe));
  EXPECT_EQ(facts.type_name, "aploop_msgs::msg::dds_::Keyframe_");
  EXPECT_EQ(facts.keys, 0u);
  for (int n : {0, 1, 7, 200}) {
    const msg::Keyframe m = to_message(sample_keyframe("wheelpi1", 1, 0, n));
    EXPECT_EQ(dds_serialized(m, testing::test_domain()).size(), cdr_size(m)) << n << " features";
  }
}

class KeyframeTransports : public ::testing::TestWithParam<bool> {};

TEST_P(KeyframeTransports, DeliverKeyframesAsSentAndDropUnsoundOnes) {
  std::unique_ptr<Transport> a, b;
  if (GetParam()) {
    DdsOptions o;
    o.domain = testing::test_domain();
    a = make_dds_transport(o);
    b = make_dds_transport(o);
  } else {
    a = make_in_process_transport();
  }
  Transport& rx = b ? *b : *a;
  const std::string topic = testing::test_namespace() + keyframe_topic("wheelpi1");
  auto sub = rx.subscribe<msg::Keyframe>(topic);
  auto pub = a->advertise<msg::Keyframe>(topic);
  ASSERT_TRUE(pub.wait_for_matched(1, 5.0));
  const Keyframe k0 = sample_keyframe("wheelpi1", 1, 0), k1 = sample_keyframe("wheelpi1", 1, 1);
  pub.publish(to_message(k0));
  msg::Keyframe bad = to_message(sample_keyframe("wheelpi1", 1, 2, 5));
  bad.map_points[0].position.y = INFINITY;
  pub.publish(bad);
  pub.publish(to_message(k1));
  std::vector<msg::Keyframe> got;
  for (int i = 0; i < 100 && got.size() + sub.dropped() < 3; ++i) {
    sub.wait(0.1);
    for (auto& m : sub.take()) got.push_back(m);
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(sub.dropped(), 1u);
  EXPECT_EQ(got[0], to_message(k0));
  expect_same(from_message(got[1]), k1);
}

INSTANTIATE_TEST_SUITE_P(Fleet, KeyframeTransports, ::testing::Values(false, true),
                         [](const auto& i) { return i.param ? "dds" : "in_process"; });

}  // namespace
}  // namespace aploop::fleet
