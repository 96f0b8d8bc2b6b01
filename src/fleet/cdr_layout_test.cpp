// The bytes Cyclone DDS sends for our types, against the bytes a ROS 2 node
// expects, computed here by hand from the .msg definitions: XCDR1 (plain
// CDR), little-endian, a 4-byte encapsulation header 00 01 00 00 (CDR_LE),
// every primitive aligned to its own size (doubles to 8) counted from the
// first byte after the header, strings as uint32 length including the NUL,
// then the characters and the NUL; fixed arrays without a length, sequences
// with a uint32 count. A mismatch here means a ROS 2 node would misread us.

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "aploop/fleet/messages.hpp"
#include "aploop/fleet/ros2_cdr.hpp"
#include "dds_wire.hpp"
#include "transport_test_support.hpp"

namespace aploop::fleet {
namespace {

// Plain CDR writer following the rules above, used to spell out the expected
// bytes field by field in .msg order.
class ExpectedCdr {
 public:
  ExpectedCdr() : bytes_{0x00, 0x01, 0x00, 0x00} {}
  ExpectedCdr& i32(std::int32_t v) { return raw(&v, 4); }
  ExpectedCdr& u32(std::uint32_t v) { return raw(&v, 4); }
  ExpectedCdr& u8(std::uint8_t v) { return raw(&v, 1); }
  ExpectedCdr& f64(double v) { return raw(&v, 8); }
  ExpectedCdr& str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size() + 1));
    for (char c : s) bytes_.push_back(static_cast<std::uint8_t>(c));
    bytes_.push_back(0);
    return *this;
  }
  ExpectedCdr& header(std::int32_t sec, std::uint32_t nanosec, const std::string& frame) {
    return i32(sec).u32(nanosec).str(frame);
  }
  [[nodiscard]] const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  // Little-endian host (x86_64, checked below): the value's own bytes.
  ExpectedCdr& raw(const void* v, std::size_t size) {
    while ((bytes_.size() - 4) % size != 0) bytes_.push_back(0);
    const auto* p = static_cast<const std::uint8_t*>(v);
    bytes_.insert(bytes_.end(), p, p + size);
    return *this;
  }
  std::vector<std::uint8_t> bytes_;
};

std::string hex(const std::vector<std::uint8_t>& b) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (i % 16 == 0) s += "\n";
    s += digits[b[i] >> 4];
    s += digits[b[i] & 15];
    s += ' ';
  }
  return s;
}

TEST(CdrLayout, HostIsLittleEndian) {
  const std::uint32_t one = 1;
  std::uint8_t first = 0;
  std::memcpy(&first, &one, 1);
  ASSERT_EQ(first, 1) << "the expected bytes below are written for a little-endian host";
}

TEST(CdrLayout, PoseStampedIsXcdr1AsRos2Expects) {
  msg::PoseStamped m;
  m.header.stamp = {1700000000, 250000000u};
  m.header.frame_id = "odom";  // 5 bytes with the NUL: the doubles need 7 bytes of padding
  m.pose.position = {1.5, -2.0, 0.25};
  m.pose.orientation = {0.0, 0.0, 0.5, 0.75};
  ExpectedCdr e;
  e.header(1700000000, 250000000u, "odom");     // std_msgs/Header: Time stamp, string frame_id
  e.f64(1.5).f64(-2.0).f64(0.25);               // geometry_msgs/Point position
  e.f64(0.0).f64(0.0).f64(0.5).f64(0.75);       // geometry_msgs/Quaternion orientation
  ASSERT_EQ(e.bytes().size(), 4u + 24u + 56u);  // header 17 bytes padded to 24
  const std::vector<std::uint8_t> got = dds_serialized(m, testing::test_domain());
  EXPECT_EQ(hex(got), hex(e.bytes()));
}

TEST(CdrLayout, ImuIsXcdr1AsRos2Expects) {
  msg::Imu m;
  m.header.stamp = {-3, 999999999u};
  m.header.frame_id = "imu_link";
  m.orientation = {0.1, 0.2, 0.3, 0.4};
  m.angular_velocity = {1.0, 2.0, 3.0};
  m.linear_acceleration = {-1.0, -2.0, 9.81};
  for (int i = 0; i < 9; ++i) {
    m.orientation_covariance[i] = 0.5 * i;
    m.angular_velocity_covariance[i] = 100.0 + i;
    m.linear_acceleration_covariance[i] = -0.25 * i;
  }
  m.orientation_covariance[0] = -1.0;  // "orientation not provided"
  ExpectedCdr e;
  e.header(-3, 999999999u, "imu_link");
  e.f64(0.1).f64(0.2).f64(0.3).f64(0.4);
  for (double v : m.orientation_covariance) e.f64(v);  // float64[9]: no length
  e.f64(1.0).f64(2.0).f64(3.0);
  for (double v : m.angular_velocity_covariance) e.f64(v);
  e.f64(-1.0).f64(-2.0).f64(9.81);
  for (double v : m.linear_acceleration_covariance) e.f64(v);
  ASSERT_EQ(e.bytes().size(), 4u + 24u + 32u + 72u + 24u + 72u + 24u + 72u);
  const std::vector<std::uint8_t> got = dds_serialized(m, testing::test_domain());
  EXPECT_EQ(hex(got), hex(e.bytes()));
}

// A uint8 followed by a uint32 (is_bigendian, step) and a uint8[] sequence.
TEST(CdrLayout, ImageAlignsAfterTheByteFieldAndCountsTheSequence) {
  msg::Image m;
  m.header.stamp = {5, 6u};
  m.header.frame_id = "cam";
  m.height = 2;
  m.width = 2;
  m.encoding = "mono8";
  m.is_bigendian = 0;
  m.step = 2;
  m.data = {1, 2, 3, 4};
  ExpectedCdr e;
  e.header(5, 6u, "cam").u32(2).u32(2).str("mono8").u8(0).u32(2);
  e.u32(4).u8(1).u8(2).u8(3).u8(4);
  const std::vector<std::uint8_t> got = dds_serialized(m, testing::test_domain());
  EXPECT_EQ(hex(got), hex(e.bytes()));
}

}  // namespace
}  // namespace aploop::fleet

namespace aploop::fleet {
namespace {

// fleet_record's own CDR encoder (used for MCAP recordings) against
// Cyclone's serializer, for every message type the issue names: the two
// were written independently, so equal bytes check both.
template <class T>
void expect_same_bytes(const T& m) {
  EXPECT_EQ(to_cdr(m), dds_serialized(m, testing::test_domain())) << ros2_type_name<T>().ros;
  EXPECT_EQ(from_cdr<T>(dds_serialized(m, testing::test_domain()), "cyclone sample"), m);
}

TEST(CdrLayout, RecordingEncoderWritesCyclonesBytes) {
  msg::PoseStamped pose;
  pose.header = {{5, 6}, "odom"};
  pose.pose.position = {1, 2, 3};
  expect_same_bytes(pose);
  msg::Imu imu;
  imu.header.frame_id = "imu0";
  imu.orientation_covariance[0] = -1;
  imu.linear_acceleration.z = 9.81;
  expect_same_bytes(imu);
  msg::Image image;
  image.header.frame_id = "cam";
  image.height = 2;
  image.width = 2;
  image.encoding = "mono8";
  image.step = 2;
  image.data = {1, 2, 3, 4};
  expect_same_bytes(image);
  msg::PointCloud2 cloud;
  cloud.width = 1;
  cloud.height = 1;
  cloud.fields = {{"x", 0, msg::PointField::FLOAT32, 1},
                  {"intensity", 4, msg::PointField::UINT8, 1}};
  cloud.point_step = 5;
  cloud.row_step = 5;
  cloud.data = {0, 0, 128, 63, 9};
  cloud.is_dense = true;
  expect_same_bytes(cloud);
  msg::Odometry odom;
  odom.header.frame_id = "odom";
  odom.child_frame_id = "base_link";
  odom.pose.covariance[0] = 0.1;
  odom.twist.covariance[35] = 0.2;
  expect_same_bytes(odom);
  msg::TFMessage tf;
  tf.transforms.resize(2);
  tf.transforms[0].child_frame_id = "a";
  tf.transforms[1].header.frame_id = "map";
  tf.transforms[1].child_frame_id = "bc";
  expect_same_bytes(tf);
}

}  // namespace
}  // namespace aploop::fleet
