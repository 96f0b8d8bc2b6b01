#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>

#include "aploop/core/error.hpp"
#include "aploop/fleet/ros2_cdr.hpp"

namespace aploop::fleet {
namespace {

// Expected bytes built field by field from the .msg definitions and the plain
// CDR rules (not from our encoder).
struct Expect {
  std::vector<std::uint8_t> b{0x00, 0x01, 0x00, 0x00};
  void pad(std::size_t n) {
    while ((b.size() - 4) % n) b.push_back(0);
  }
  void le(std::uint64_t v, std::size_t n) {
    pad(n);
    for (std::size_t i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void f64(double v) { le(std::bit_cast<std::uint64_t>(v), 8); }
  void str(const std::string& s) {
    le(s.size() + 1, 4);
    b.insert(b.end(), s.begin(), s.end());
    b.push_back(0);
  }
  // The whole sample: padded to 4 bytes, the count in the options byte.
  std::vector<std::uint8_t> sample() const {
    std::vector<std::uint8_t> out = b;
    const std::size_t pad = (4 - out.size() % 4) % 4;
    out.insert(out.end(), pad, 0);
    out[3] = static_cast<std::uint8_t>(pad);
    return out;
  }
};

msg::PoseStamped pose(const std::string& frame) {
  msg::PoseStamped p;
  p.header.stamp = {12, 345};
  p.header.frame_id = frame;
  p.pose.position = {1.5, -2.0, 3.25};
  p.pose.orientation = {0.0, 0.0, std::sqrt(0.5), std::sqrt(0.5)};
  return p;
}

TEST(Ros2Cdr, PoseStampedHasTheRos2Layout) {
  for (const std::string frame : {"map", "odom", ""}) {
    const msg::PoseStamped p = pose(frame);
    Expect e;
    e.le(12, 4);
    e.le(345, 4);
    e.str(frame);
    for (const double v : {1.5, -2.0, 3.25, 0.0, 0.0, std::sqrt(0.5), std::sqrt(0.5)}) e.f64(v);
    EXPECT_EQ(to_cdr(p), e.sample()) << "frame '" << frame << "'";
    // "map\0" ends at body offset 16, already 8-aligned: 72 body bytes.
    if (frame == "map") {
      EXPECT_EQ(e.b.size(), 4u + 72u);
    }
    // "odom\0" ends at 17: 7 bytes of padding before position.x at 24.
    if (frame == "odom") {
      EXPECT_EQ(e.b.size(), 4u + 80u);
    }
    EXPECT_EQ(from_cdr<msg::PoseStamped>(e.b, "pose"), p);
  }
}

TEST(Ros2Cdr, ImuHasTheRos2Layout) {
  msg::Imu m;
  m.header = {{1, 2}, "imu"};
  m.orientation_covariance[0] = -1.0;  // "orientation not provided"
  m.angular_velocity = {0.1, 0.2, 0.3};
  m.linear_acceleration = {0.0, 0.0, 9.81};
  for (int i = 0; i < 9; ++i) m.linear_acceleration_covariance[static_cast<std::size_t>(i)] = i;
  Expect e;
  e.le(1, 4);
  e.le(2, 4);
  e.str("imu");
  for (const double v : {0.0, 0.0, 0.0, 1.0}) e.f64(v);
  for (const double v : m.orientation_covariance) e.f64(v);
  for (const double v : {0.1, 0.2, 0.3}) e.f64(v);
  for (const double v : m.angular_velocity_covariance) e.f64(v);
  for (const double v : {0.0, 0.0, 9.81}) e.f64(v);
  for (const double v : m.linear_acceleration_covariance) e.f64(v);
  EXPECT_EQ(e.b.size(), 4u + 16u + 37u * 8u);
  EXPECT_EQ(to_cdr(m), e.sample());
  EXPECT_EQ(from_cdr<msg::Imu>(e.b, "imu"), m);
}

TEST(Ros2Cdr, ImageAndPointCloudCarryTheirSequences) {
  msg::Image img;
  img.header.frame_id = "cam";
  img.height = 2;
  img.width = 3;
  img.encoding = "mono8";
  img.step = 3;
  img.data = {1, 2, 3, 4, 5, 6};
  Expect e;
  e.le(0, 4);
  e.le(0, 4);
  e.str("cam");
  e.le(2, 4);
  e.le(3, 4);
  e.str("mono8");
  e.le(0, 1);
  e.le(3, 4);
  e.le(6, 4);
  e.b.insert(e.b.end(), img.data.begin(), img.data.end());
  EXPECT_EQ(to_cdr(img), e.sample());
  EXPECT_EQ(e.sample()[3], 2);  // 46 body bytes + 2 of padding
  EXPECT_EQ(from_cdr<msg::Image>(e.b, "image"), img);

  msg::PointCloud2 cloud;
  cloud.height = 1;
  cloud.width = 2;
  cloud.fields = {{"x", 0, msg::PointField::FLOAT32, 1}, {"y", 4, msg::PointField::FLOAT32, 1}};
  cloud.point_step = 8;
  cloud.row_step = 16;
  cloud.data.assign(16, 7);
  cloud.is_dense = true;
  EXPECT_EQ(from_cdr<msg::PointCloud2>(to_cdr(cloud), "cloud"), cloud);

  msg::TFMessage tf;
  tf.transforms.resize(3);
  tf.transforms[1].child_frame_id = "base_link";
  tf.transforms[2].transform.translation.x = 4.0;
  EXPECT_EQ(from_cdr<msg::TFMessage>(to_cdr(tf), "tf"), tf);

  msg::Odometry odom;
  odom.child_frame_id = "base";
  odom.pose.covariance[35] = 0.5;
  odom.twist.twist.angular.z = 0.25;
  EXPECT_EQ(from_cdr<msg::Odometry>(to_cdr(odom), "odom"), odom);
}

TEST(Ros2Cdr, TruncatedAndMalformedSamplesAreErrors) {
  msg::TFMessage tf;
  tf.transforms.resize(2);
  tf.transforms[0].header.frame_id = "map";
  const auto bytes = to_cdr(tf);
  for (std::size_t n = 0; n + 3 < bytes.size(); ++n) {
    EXPECT_THROW((void)from_cdr<msg::TFMessage>({bytes.data(), n}, "tf"), Error) << n;
  }
  // A sequence count far beyond the sample: refused before allocating.
  std::vector<std::uint8_t> huge = {0x00, 0x01, 0x00, 0x00, 0xff, 0xff, 0xff, 0x7f};
  try {
    (void)from_cdr<msg::TFMessage>(huge, "/tf from robot2");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/tf from robot2: byte 8, field transforms"),
              std::string::npos)
        << e.what();
  }
  // Not plain CDR (XCDR2 encapsulation 00 07) and bytes left over.
  auto xcdr2 = to_cdr(pose("map"));
  xcdr2[1] = 0x07;
  EXPECT_THROW((void)from_cdr<msg::PoseStamped>(xcdr2, "pose"), Error);
  auto longer = to_cdr(pose("map"));
  longer.insert(longer.end(), 8, 0);
  EXPECT_THROW((void)from_cdr<msg::PoseStamped>(longer, "pose"), Error);
  // A string without its NUL.
  auto no_nul = to_cdr(pose("map"));
  no_nul[4 + 8 + 4 + 3] = 'x';
  EXPECT_THROW((void)from_cdr<msg::PoseStamped>(no_nul, "pose"), Error);
}

TEST(Ros2Cdr, BigEndianSamplesAreReadToo) {
  // 00 00: CDR_BE, which a big-endian sender may use.
  std::vector<std::uint8_t> be = {0x00, 0x00, 0x00, 0x00, 0, 0, 0, 7, 0, 0, 0, 9};
  const msg::Time t = from_cdr<msg::Time>(be, "time");
  EXPECT_EQ(t.sec, 7);
  EXPECT_EQ(t.nanosec, 9u);
}

TEST(Ros2Schemas, ListsNestedDefinitionsOnce) {
  const std::string s = ros2msg_schema("nav_msgs/msg/Odometry");
  EXPECT_EQ(s.rfind("std_msgs/Header header\nstring child_frame_id\n", 0), 0u);
  for (const char* nested : {"MSG: std_msgs/Header\n", "MSG: builtin_interfaces/Time\n",
                             "MSG: geometry_msgs/PoseWithCovariance\n", "MSG: geometry_msgs/Pose\n",
                             "MSG: geometry_msgs/Point\n", "MSG: geometry_msgs/Quaternion\n",
                             "MSG: geometry_msgs/TwistWithCovariance\n",
                             "MSG: geometry_msgs/Twist\n", "MSG: geometry_msgs/Vector3\n"}) {
    const auto at = s.find(nested);
    ASSERT_NE(at, std::string::npos) << nested;
    EXPECT_EQ(s.find(nested, at + 1), std::string::npos) << nested << " twice";
    EXPECT_EQ(s.substr(at - 81, 81), std::string(80, '=') + "\n");
  }
  EXPECT_EQ(ros2msg_schema("geometry_msgs/msg/Wrench"), "");
  for (const std::string_view t : known_ros2_types()) EXPECT_NE(ros2msg_schema(t), "") << t;
  EXPECT_EQ(known_ros2_types().size(), 18u);
}

}  // namespace
}  // namespace aploop::fleet
