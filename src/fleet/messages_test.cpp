#include "aploop/fleet/messages.hpp"

#include <gtest/gtest.h>

#include "aploop/fleet/message_types.hpp"
#include "aploop/fleet/transport.hpp"
#include "dds_wire.hpp"

namespace aploop::fleet {
namespace {

// The names rmw_cyclonedds_cpp registers and `ros2 topic list -t` prints.
TEST(Ros2TypeNames, MatchRmwCycloneDdsAndRos2Tools) {
  EXPECT_EQ(ros2_type_name<msg::PoseStamped>().dds, "geometry_msgs::msg::dds_::PoseStamped_");
  EXPECT_EQ(ros2_type_name<msg::PoseStamped>().ros, "geometry_msgs/msg/PoseStamped");
  EXPECT_EQ(ros2_type_name<msg::Imu>().dds, "sensor_msgs::msg::dds_::Imu_");
  EXPECT_EQ(ros2_type_name<msg::Image>().ros, "sensor_msgs/msg/Image");
  EXPECT_EQ(ros2_type_name<msg::PointCloud2>().dds, "sensor_msgs::msg::dds_::PointCloud2_");
  EXPECT_EQ(ros2_type_name<msg::Odometry>().dds, "nav_msgs::msg::dds_::Odometry_");
  EXPECT_EQ(ros2_type_name<msg::TFMessage>().dds, "tf2_msgs::msg::dds_::TFMessage_");
  EXPECT_EQ(ros2_type_name<msg::Time>().dds, "builtin_interfaces::msg::dds_::Time_");
  EXPECT_EQ(ros2_type_name<msg::Header>().ros, "std_msgs/msg/Header");
}

TEST(Ros2TypeNames, DdsNamesMapBackToRosNames) {
  EXPECT_EQ(ros_type_from_dds("geometry_msgs::msg::dds_::PoseStamped_"),
            "geometry_msgs/msg/PoseStamped");
  EXPECT_EQ(ros_type_from_dds(ros2_type_name<msg::TFMessage>().dds),
            ros2_type_name<msg::TFMessage>().ros);
  EXPECT_EQ(ros_type_from_dds("std_srvs::srv::dds_::Trigger_Request_"),
            "std_srvs/srv/Trigger_Request");
  EXPECT_EQ(ros_type_from_dds("HelloWorldData::Msg"), "HelloWorldData::Msg");
}

// The IDL compiled here declares, for every type, the DDS type name of
// rmw_cyclonedds_cpp and no key (ROS 2 topics are keyless: one instance).
TEST(Ros2TypeNames, IdlDescriptorsAreKeylessWithTheRosDdsNames) {
  std::apply(
      [](auto... tag) {
        (
            [&] {
              using T = decltype(tag);
              const DdsTypeFacts facts = dds_type_facts(typeid(T));
              EXPECT_EQ(facts.type_name, ros2_type_name<T>().dds);
              EXPECT_EQ(facts.keys, 0u) << facts.type_name;
            }(),
            ...);
      },
      MessageTypes{});
}

// Defaults of the .msg files: zeros, the identity quaternion.
TEST(Messages, DefaultsFollowTheMsgFiles) {
  const msg::Pose p;
  EXPECT_EQ(p.orientation.w, 1.0);
  EXPECT_EQ(p.orientation.x, 0.0);
  const msg::Imu imu;
  EXPECT_EQ(imu.orientation_covariance[0], 0.0);
  EXPECT_EQ(msg::PointField::FLOAT64, 8);
  EXPECT_EQ(msg::PointField::INT8, 1);
}

}  // namespace
}  // namespace aploop::fleet
