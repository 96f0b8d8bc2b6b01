#include "aploop/fleet/message_yaml.hpp"

#include <gtest/gtest.h>

#include "aploop/core/error.hpp"
#include "aploop/fleet/message_types.hpp"

namespace aploop::fleet {
namespace {

TEST(MessageYaml, PrintsAsRos2TopicEcho) {
  msg::PoseStamped p;
  p.header.stamp = {12, 5u};
  p.header.frame_id = "map";
  p.pose.position.x = 1.5;
  EXPECT_EQ(to_yaml(p),
            "header:\n  stamp:\n    sec: 12\n    nanosec: 5\n  frame_id: map\n"
            "pose:\n  position:\n    x: 1.5\n    y: 0.0\n    z: 0.0\n"
            "  orientation:\n    x: 0.0\n    y: 0.0\n    z: 0.0\n    w: 1.0\n");
  msg::TFMessage tf;
  tf.transforms.resize(1);
  tf.transforms[0].child_frame_id = "base";
  const std::string text = to_yaml(tf);
  EXPECT_NE(text.find("transforms:\n- header:\n    stamp:\n      sec: 0\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("\n  child_frame_id: base\n"), std::string::npos) << text;
  msg::Header empty;
  EXPECT_EQ(to_yaml(empty), "stamp:\n  sec: 0\n  nanosec: 0\nframe_id: ''\n");
  msg::Image image;
  image.data.assign(100, 1);
  EXPECT_NE(to_yaml(image).find("data: '<sequence type: uint8, length: 100>'"), std::string::npos);
}

TEST(MessageYaml, ReadsPartialFlowValuesAndRoundTrips) {
  const auto p =
      from_yaml<msg::PoseStamped>("{header: {frame_id: odom}, pose: {position: {x: 2.5, y: -1}}}");
  EXPECT_EQ(p.header.frame_id, "odom");
  EXPECT_EQ(p.pose.position.x, 2.5);
  EXPECT_EQ(p.pose.position.y, -1.0);
  EXPECT_EQ(p.pose.orientation.w, 1.0);  // default kept
  EXPECT_EQ(from_yaml<msg::PoseStamped>(to_yaml(p)), p);
  msg::Imu imu;
  imu.orientation_covariance[4] = 0.125;
  imu.header.frame_id = "it's: odd";
  EXPECT_EQ(from_yaml<msg::Imu>(to_yaml(imu)), imu);
  EXPECT_EQ(from_yaml<msg::Time>(""), msg::Time{});
}

TEST(MessageYaml, RefusesBadValuesNamingTheField) {
  const auto message = [](auto parse) -> std::string {
    try {
      parse();
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(message([] { (void)from_yaml<msg::Point>("{x: 1, q: 2}"); }),
            "values (geometry_msgs/msg/Point): q: unknown field (known: x, y, z)");
  EXPECT_EQ(message([] { (void)from_yaml<msg::PoseStamped>("{pose: {position: {x: abc}}}"); }),
            "values (geometry_msgs/msg/PoseStamped): pose.position.x: 'abc' is not a number");
  EXPECT_EQ(message([] { (void)from_yaml<msg::Time>("{sec: 1.5}"); }),
            "values (builtin_interfaces/msg/Time): sec: '1.5' is not an integer");
  EXPECT_EQ(message([] { (void)from_yaml<msg::Time>("{nanosec: -1}"); }),
            "values (builtin_interfaces/msg/Time): nanosec: '-1' is out of range for uint32");
  EXPECT_NE(message([] {
              (void)from_yaml<msg::Imu>("{orientation_covariance: [1, 2]}");
            }).find("expected 9 elements, not 2"),
            std::string::npos);
  EXPECT_NE(message([] { (void)from_yaml<msg::Point>("{x: [1"); }).find("not YAML"),
            std::string::npos);
  EXPECT_NE(message([] { (void)from_yaml<msg::Point>("[1, 2]"); }).find("expected a mapping"),
            std::string::npos);
}

TEST(MessageTypes, FindsTypesByRosShortAndDdsNames) {
  std::string seen;
  EXPECT_TRUE(visit_message_type("geometry_msgs/msg/PoseStamped",
                                 [&]<class T>() { seen = ros2_type_name<T>().ros; }));
  EXPECT_EQ(seen, "geometry_msgs/msg/PoseStamped");
  EXPECT_TRUE(
      visit_message_type("sensor_msgs/Imu", [&]<class T>() { seen = ros2_type_name<T>().ros; }));
  EXPECT_EQ(seen, "sensor_msgs/msg/Imu");
  EXPECT_TRUE(visit_message_type("tf2_msgs::msg::dds_::TFMessage_",
                                 [&]<class T>() { seen = ros2_type_name<T>().ros; }));
  EXPECT_EQ(seen, "tf2_msgs/msg/TFMessage");
  EXPECT_FALSE(visit_message_type("std_msgs/msg/String", []<class T>() {}));
  EXPECT_FALSE(visit_message_type("sensor_msgs/Imuu", []<class T>() {}));
  EXPECT_EQ(message_type_names().size(), 18u);
}

}  // namespace
}  // namespace aploop::fleet
