#include "aploop/fleet/transport.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <utility>

#include "aploop/core/error.hpp"
#include "aploop/fleet/dds_transport.hpp"
#include "transport_test_support.hpp"

namespace aploop::fleet {
namespace {

using testing::test_domain;
using testing::test_namespace;

// A writing and a reading side: one in-process bus, or two DDS participants
// of this process (Cyclone delivers between them locally but applies the
// same matching and history rules; transport_peer_test.cpp repeats the
// delivery and history tests between two processes).
struct Sides {
  std::unique_ptr<Transport> writer;
  std::unique_ptr<Transport> reader;  // may be the same bus as writer
  Transport& r() { return reader ? *reader : *writer; }
  Transport& w() { return *writer; }
};

Sides make_sides(bool dds) {
  if (!dds) return {make_in_process_transport(), nullptr};
  DdsOptions o;
  o.domain = test_domain();
  return {make_dds_transport(o), make_dds_transport(o)};
}

msg::Header header(int sec, std::string frame) {
  msg::Header h;
  h.stamp.sec = sec;
  h.stamp.nanosec = 123456789u;
  h.frame_id = std::move(frame);
  return h;
}

msg::PoseStamped pose_sample(int i) {
  msg::PoseStamped p;
  p.header = header(i, "map");
  p.pose.position = {0.5 * i, -1.25, 3.0};
  p.pose.orientation = {0.0, 0.0, std::sin(0.1 * i), std::cos(0.1 * i)};
  return p;
}

class BothTransports : public ::testing::TestWithParam<bool> {};

// Publishes `sent` on a fresh topic and returns what the reader took.
template <class T>
std::vector<T> round_trip(Sides& s, const std::string& topic, const std::vector<T>& sent) {
  auto sub = s.r().template subscribe<T>(topic);
  auto pub = s.w().template advertise<T>(topic);
  EXPECT_TRUE(pub.wait_for_matched(1, 5.0)) << topic;
  for (const T& m : sent) pub.publish(m);
  EXPECT_TRUE(pub.wait_for_acknowledgments(5.0));
  std::vector<T> got;
  while (got.size() < sent.size() && sub.wait(2.0)) {
    for (T& m : sub.take()) got.push_back(std::move(m));
  }
  return got;
}

TEST_P(BothTransports, DeliverTheSameMessagesOfEveryType) {
  Sides s = make_sides(GetParam());
  const std::string ns = test_namespace();

  const std::vector<msg::PoseStamped> poses{pose_sample(1), pose_sample(2), pose_sample(3)};
  EXPECT_EQ(round_trip(s, ns + "/pose", poses), poses);

  msg::Imu imu;
  imu.header = header(7, "imu_link");
  imu.orientation = {0.1 / 0.974679434, 0.2 / 0.974679434, 0.3 / 0.974679434,
                     0.9 / 0.974679434};  // unit
  imu.angular_velocity = {0.01, -0.02, 0.03};
  imu.linear_acceleration = {0.0, 0.0, 9.81};
  // Real covariances (symmetric, positive definite): anything else is
  // dropped on arrival (DropsUnsoundSamplesAndCountsThem).
  for (int i = 0; i < 3; ++i) {
    imu.orientation_covariance[4 * i] = 1 + i;
    imu.angular_velocity_covariance[4 * i] = 11 + i;
    imu.linear_acceleration_covariance[4 * i] = 21 + i;
  }
  imu.angular_velocity_covariance[1] = imu.angular_velocity_covariance[3] = 0.5;
  EXPECT_EQ(round_trip(s, ns + "/imu", std::vector{imu}), std::vector{imu});

  msg::Image image;
  image.header = header(8, "camera");
  image.height = 3;
  image.width = 5;
  image.encoding = "rgb8";
  image.step = 15;
  for (int i = 0; i < 45; ++i) image.data.push_back(static_cast<std::uint8_t>(7 * i));
  EXPECT_EQ(round_trip(s, ns + "/image", std::vector{image}), std::vector{image});

  msg::PointCloud2 cloud;
  cloud.header = header(9, "lidar");
  cloud.height = 1;
  cloud.width = 2;
  cloud.fields = {{"x", 0, msg::PointField::FLOAT32, 1},
                  {"y", 4, msg::PointField::FLOAT32, 1},
                  {"z", 8, msg::PointField::FLOAT32, 1}};
  cloud.point_step = 12;
  cloud.row_step = 24;
  cloud.data.assign(24, 0x5a);
  cloud.is_dense = true;
  EXPECT_EQ(round_trip(s, ns + "/points", std::vector{cloud}), std::vector{cloud});

  msg::Odometry odom;
  odom.header = header(10, "odom");
  odom.child_frame_id = "base_link";
  odom.pose.pose = pose_sample(4).pose;
  odom.pose.covariance[0] = 0.01;
  odom.pose.covariance[35] = 0.02;
  odom.twist.twist.linear.x = 0.3;
  odom.twist.covariance[7] = 0.5;
  EXPECT_EQ(round_trip(s, ns + "/odom", std::vector{odom}), std::vector{odom});

  msg::TFMessage tf;
  for (int i = 0; i < 3; ++i) {
    msg::TransformStamped t;
    t.header = header(i, "world");
    t.child_frame_id = "robot" + std::to_string(i) + "/map";
    t.transform.translation = {1.0 * i, 2.0, 0.0};
    tf.transforms.push_back(t);
  }
  EXPECT_EQ(round_trip(s, ns + "/tf", std::vector{tf}), std::vector{tf});
}

// rmw_qos_profile_default keeps the last 10: a reader that takes only after
// 20 writes gets samples 10..19.
TEST_P(BothTransports, ReaderThatTakesLateGetsTheLastDepthSamples) {
  Sides s = make_sides(GetParam());
  const std::string topic = test_namespace() + "/late";
  auto sub = s.r().subscribe<msg::PoseStamped>(topic, Qos::defaults());
  auto pub = s.w().advertise<msg::PoseStamped>(topic, Qos::defaults());
  ASSERT_TRUE(pub.wait_for_matched(1, 5.0));
  for (int i = 0; i < 20; ++i) pub.publish(pose_sample(i));
  ASSERT_TRUE(pub.wait_for_acknowledgments(5.0));
  const std::vector<msg::PoseStamped> got = sub.take();
  ASSERT_EQ(got.size(), 10u);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(got[i], pose_sample(10 + i));
  EXPECT_TRUE(sub.take().empty());
}

// DDS request/offered: a reliable reader is not matched with a best-effort
// writer (it gets nothing); a best-effort reader takes from a reliable one.
TEST_P(BothTransports, ReliableReaderDoesNotMatchBestEffortWriter) {
  Sides s = make_sides(GetParam());
  const std::string topic = test_namespace() + "/qos";
  auto reliable = s.r().subscribe<msg::PoseStamped>(topic, Qos::defaults());
  auto best_effort = s.r().subscribe<msg::PoseStamped>(topic, Qos::sensor_data());
  auto be_writer = s.w().advertise<msg::PoseStamped>(topic, Qos::sensor_data());
  // Discovery of the matching pair also announced the other reader.
  ASSERT_TRUE(best_effort.wait_for_matched(1, 5.0));
  EXPECT_FALSE(reliable.wait_for_matched(1, 0.3));
  EXPECT_EQ(be_writer.matched(), 1u);
  be_writer.publish(pose_sample(1));
  ASSERT_TRUE(best_effort.wait(2.0));
  EXPECT_EQ(best_effort.take(), std::vector{pose_sample(1)});
  EXPECT_FALSE(reliable.wait(0.2));

  auto rel_writer = s.w().advertise<msg::PoseStamped>(topic, Qos::defaults());
  ASSERT_TRUE(rel_writer.wait_for_matched(2, 5.0));
  EXPECT_EQ(reliable.matched(), 1u);
  EXPECT_EQ(best_effort.matched(), 2u);
}

// A transient-local writer replays its history to a reader that joins later
// (ROS 2's /tf_static); a volatile reader of the same writer gets nothing old.
TEST_P(BothTransports, TransientLocalWriterReplaysToLateReaders) {
  Sides s = make_sides(GetParam());
  const std::string topic = test_namespace() + "/latched";
  Qos latched = Qos::defaults();
  latched.durability = Durability::kTransientLocal;
  latched.depth = 3;
  auto pub = s.w().advertise<msg::PoseStamped>(topic, latched);
  for (int i = 0; i < 5; ++i) pub.publish(pose_sample(i));
  auto sub = s.r().subscribe<msg::PoseStamped>(topic, latched);
  ASSERT_TRUE(sub.wait_for_matched(1, 5.0));
  std::vector<msg::PoseStamped> got;
  while (got.size() < 3 && sub.wait(2.0))
    for (auto& m : sub.take()) got.push_back(m);
  EXPECT_EQ(got, (std::vector{pose_sample(2), pose_sample(3), pose_sample(4)}));
}

TEST_P(BothTransports, RefusesASecondTypeOnATopic) {
  Sides s = make_sides(GetParam());
  const std::string topic = test_namespace() + "/typed";
  auto pub = s.w().advertise<msg::PoseStamped>(topic);
  EXPECT_THROW(s.w().advertise<msg::Imu>(topic), Error);
}

// A robot sending NaN poses or a broken covariance must not reach the others:
// the sample is dropped and counted, the good ones around it still arrive.
TEST_P(BothTransports, DropsUnsoundSamplesAndCountsThem) {
  Sides s = make_sides(GetParam());
  const std::string topic = test_namespace() + "/odom";
  auto sub = s.r().subscribe<msg::Odometry>(topic);
  auto pub = s.w().advertise<msg::Odometry>(topic);
  ASSERT_TRUE(pub.wait_for_matched(1, 5.0));
  msg::Odometry good;
  good.pose.covariance[0] = good.pose.covariance[7] = 0.01;
  msg::Odometry nan_pose = good;
  nan_pose.pose.pose.position.x = std::nan("");
  msg::Odometry asymmetric = good;
  asymmetric.pose.covariance[1] = 0.5;  // (0,1) without (1,0)
  msg::Odometry indefinite = good;
  indefinite.twist.covariance[0] = -1.0;
  for (const msg::Odometry& m : {good, nan_pose, asymmetric, indefinite, good}) pub.publish(m);
  EXPECT_TRUE(pub.wait_for_acknowledgments(5.0));
  std::vector<msg::Odometry> got;
  for (int i = 0; i < 50 && got.size() + sub.dropped() < 5; ++i) {
    sub.wait(0.1);
    for (auto& m : sub.take()) got.push_back(m);
  }
  EXPECT_EQ(got.size(), 2u);
  EXPECT_EQ(sub.dropped(), 3u);
}

INSTANTIATE_TEST_SUITE_P(Fleet, BothTransports, ::testing::Values(false, true),
                         [](const auto& info) {
                           return info.param ? "dds_one_process" : "in_process";
                         });

TEST(Transport, ResolvesNamesUnderTheRobotAndRefusesBadOnes) {
  TransportOptions o;
  o.robot = "wheelpi1";
  auto t = make_in_process_transport(o);
  EXPECT_EQ(t->resolve("pose"), "/wheelpi1/pose");
  EXPECT_EQ(t->resolve("/tf"), "/tf");
  EXPECT_EQ(make_in_process_transport()->resolve("pose"), "/pose");
  EXPECT_THROW(t->resolve("a//b"), Error);
  EXPECT_THROW(t->advertise<msg::PoseStamped>("2pose"), Error);
  Qos zero;
  zero.depth = 0;
  EXPECT_THROW(t->advertise<msg::PoseStamped>("pose", zero), Error);
  o.robot = "bad/name";
  EXPECT_THROW(make_in_process_transport(o), Error);
}

TEST(Transport, DiscoveryListsTopicsWithTheirRosTypes) {
  DdsOptions o;
  o.domain = test_domain();
  auto a = make_dds_transport(o);
  auto b = make_dds_transport(o);
  const std::string topic = test_namespace() + "/discovered";
  auto pub = a->advertise<msg::Odometry>(topic);
  auto sub = a->subscribe<msg::Odometry>(topic);
  ASSERT_TRUE(pub.wait_for_matched(1, 5.0));
  bool found = false;
  for (int attempt = 0; attempt < 50 && !found; ++attempt) {
    for (const TopicInfo& t : b->discover(0.05)) {
      if (t.name != topic) continue;
      found = true;
      EXPECT_EQ(t.dds_name, "rt" + topic);
      EXPECT_EQ(t.types, std::vector<std::string>{"nav_msgs/msg/Odometry"});
      EXPECT_EQ(t.publishers, 1u);
      EXPECT_EQ(t.subscribers, 1u);
    }
  }
  EXPECT_TRUE(found) << topic << " not discovered";

  auto local = make_in_process_transport();
  auto p2 = local->advertise<msg::Imu>("/imu");
  const auto topics = local->discover(0);
  ASSERT_EQ(topics.size(), 1u);
  EXPECT_EQ(topics[0].types, std::vector<std::string>{"sensor_msgs/msg/Imu"});
}

class DomainEnvironment : public ::testing::Test {
 protected:
  void TearDown() override { ::unsetenv("ROS_DOMAIN_ID"); }
};

TEST_F(DomainEnvironment, ReadsRosDomainIdAsRos2Does) {
  ::unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(ros_domain_id_from_environment(), 0);
  ::setenv("ROS_DOMAIN_ID", "", 1);
  EXPECT_EQ(ros_domain_id_from_environment(), 0);
  ::setenv("ROS_DOMAIN_ID", "42", 1);
  EXPECT_EQ(ros_domain_id_from_environment(), 42);
  ::setenv("ROS_DOMAIN_ID", "232", 1);
  EXPECT_EQ(ros_domain_id_from_environment(), 232);
  for (const char* bad : {"233", "-1", "7x", "abc", "1e2"}) {
    ::setenv("ROS_DOMAIN_ID", bad, 1);
    EXPECT_THROW((void)ros_domain_id_from_environment(), Error) << bad;
  }
  DdsOptions o;
  o.domain = 300;
  EXPECT_NE(o.validate(), "");
}

TEST(Qos, ProfilesAreRos2Defaults) {
  EXPECT_EQ(Qos::defaults().reliability, Reliability::kReliable);
  EXPECT_EQ(Qos::defaults().depth, 10u);
  EXPECT_EQ(Qos::defaults().durability, Durability::kVolatile);
  EXPECT_EQ(Qos::sensor_data().reliability, Reliability::kBestEffort);
  EXPECT_EQ(Qos::sensor_data().depth, 5u);
  EXPECT_EQ(Qos::profile("sensor_data"), Qos::sensor_data());
  EXPECT_THROW(Qos::profile("fast"), Error);
  EXPECT_FALSE(Qos::compatible(Qos::sensor_data(), Qos::defaults()));
  EXPECT_TRUE(Qos::compatible(Qos::defaults(), Qos::sensor_data()));
}

}  // namespace
}  // namespace aploop::fleet
