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

#include "aploop/fleet/keyframe_msg.hpp"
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
  ExpectedCdr& boolean(bool v) { return u8(v ? 1 : 0); }  // CDR boolean: one byte, 0 or 1
  ExpectedCdr& i64(std::int64_t v) { return raw(&v, 8); }
  ExpectedCdr& u64(std::uint64_t v) { return raw(&v, 8); }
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
  /// The whole sample: padded at the end to a multiple of 4 with the count
  /// of padding bytes in the low bits of the encapsulation options (XTypes
  /// 1.3, 7.6.3.1.2), as Cyclone sends it; readers, rmw_cyclonedds's too,
  /// skip the padding.
  [[nodiscard]] std::vector<std::uint8_t> bytes() const {
    std::vector<std::uint8_t> out = bytes_;
    const std::size_t pad = (4 - out.size() % 4) % 4;
    out.insert(out.end(), pad, 0);
    out[3] = static_cast<std::uint8_t>(pad);
    return out;
  }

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

// What Cyclone puts on the wire for `m` is the sample spelled out in `e`.
template <class T>
void expect_on_the_wire(const T& m, const ExpectedCdr& e) {
  EXPECT_EQ(hex(dds_serialized(m, testing::test_domain())), hex(e.bytes()));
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
  expect_on_the_wire(m, e);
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
  expect_on_the_wire(m, e);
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
  expect_on_the_wire(m, e);
}

// sensor_msgs/PointCloud2: a sequence of structs (PointField: string,
// uint32, uint8, uint32, so each element ends unaligned and the next one's
// string length is padded), then bool, uint32s, uint8[] and a final bool.
TEST(CdrLayout, PointCloud2PadsInsideItsFieldSequence) {
  msg::PointCloud2 m;
  m.header.stamp = {7, 8u};
  m.header.frame_id = "lidar";
  m.height = 1;
  m.width = 2;
  m.fields = {{"x", 0, msg::PointField::FLOAT32, 1}, {"intensity", 4, msg::PointField::UINT8, 1}};
  m.is_bigendian = false;
  m.point_step = 5;
  m.row_step = 10;
  m.data = {0, 0, 128, 63, 9, 0, 0, 0, 64, 10};
  m.is_dense = true;
  ExpectedCdr e;
  e.header(7, 8u, "lidar").u32(1).u32(2);
  e.u32(2);                        // PointField[] fields: count
  e.str("x").u32(0).u8(7).u32(1);  // name, offset, datatype FLOAT32, count
  e.str("intensity").u32(4).u8(2).u32(1);
  e.boolean(false).u32(5).u32(10);  // is_bigendian, point_step, row_step
  e.u32(10);                        // uint8[] data: count, then the bytes
  for (std::uint8_t b : m.data) e.u8(b);
  e.boolean(true);  // is_dense
  // Offsets after the 4-byte header: header 0..17, height 20, width 24,
  // count 28, "x" 32..37, offset 40, datatype 44, count 48, "intensity"
  // 52..65, offset 68, datatype 72, count 76, is_bigendian 80, point_step
  // 84, row_step 88, data count 92, data 96..105, is_dense 106; then one
  // byte of final padding, so the options say 00 01.
  ASSERT_EQ(e.bytes().size(), 4u + 107u + 1u);
  ASSERT_EQ(e.bytes()[3], 1);
  expect_on_the_wire(m, e);
}

// nav_msgs/Odometry: a second string (child_frame_id) before the doubles and
// the two float64[36] covariances.
TEST(CdrLayout, OdometryIsXcdr1AsRos2Expects) {
  msg::Odometry m;
  m.header.stamp = {12, 34u};
  m.header.frame_id = "odom";
  m.child_frame_id = "base_link";  // 4 + 10 bytes after "odom" ends at 17: pad to 20, end 34
  m.pose.pose.position = {1, 2, 3};
  m.pose.pose.orientation = {0, 0, 0.6, 0.8};
  m.twist.twist.linear = {0.5, 0, 0};
  m.twist.twist.angular = {0, 0, -0.25};
  for (int i = 0; i < 36; ++i) {
    m.pose.covariance[i] = 0.01 * i;
    m.twist.covariance[i] = -1.0 * i;
  }
  ExpectedCdr e;
  e.header(12, 34u, "odom").str("base_link");
  e.f64(1).f64(2).f64(3).f64(0).f64(0).f64(0.6).f64(0.8);  // PoseWithCovariance.pose
  for (double v : m.pose.covariance) e.f64(v);             // float64[36], no length
  e.f64(0.5).f64(0).f64(0).f64(0).f64(0).f64(-0.25);       // TwistWithCovariance.twist
  for (double v : m.twist.covariance) e.f64(v);
  ASSERT_EQ(e.bytes().size(), 4u + 40u + 56u + 288u + 48u + 288u);  // doubles from offset 40
  expect_on_the_wire(m, e);
}

// tf2_msgs/TFMessage against bytes from outside this project: the example
// TFMessage of foxglove/cdr's reader tests (src/CdrReader.test.ts), the CDR
// library Foxglove uses to read ROS 2 recordings, written independently of
// Cyclone and of our encoder. One transform base_link -> radar at
// 1490149580.117017840 s, translation (3.835, 0, 0), identity rotation.
TEST(CdrLayout, TFMessageGivesTheBytesOfAnIndependentCdrLibrary) {
  const std::string golden =
      "0001000001000000cce0d158f08cf9060a000000626173655f6c696e6b000000"
      "060000007261646172000000ae47e17a14ae0e40000000000000000000000000"
      "0000000000000000000000000000000000000000000000000000000000000000"
      "0000f03f";
  std::vector<std::uint8_t> bytes;
  for (std::size_t i = 0; i + 1 < golden.size(); i += 2)
    bytes.push_back(static_cast<std::uint8_t>(std::stoi(golden.substr(i, 2), nullptr, 16)));
  msg::TFMessage m;
  m.transforms.resize(1);
  m.transforms[0].header.stamp = {1490149580, 117017840u};
  m.transforms[0].header.frame_id = "base_link";
  m.transforms[0].child_frame_id = "radar";
  m.transforms[0].transform.translation = {3.835, 0, 0};
  m.transforms[0].transform.rotation = {0, 0, 0, 1};
  ExpectedCdr e;  // the same bytes, spelled out from the .msg files
  e.u32(1).header(1490149580, 117017840u, "base_link").str("radar");
  e.f64(3.835).f64(0).f64(0).f64(0).f64(0).f64(0).f64(1);
  ASSERT_EQ(hex(e.bytes()), hex(bytes));
  EXPECT_EQ(hex(dds_serialized(m, testing::test_domain())), hex(bytes));
  EXPECT_EQ(hex(to_cdr(m)), hex(bytes));
  EXPECT_EQ(from_cdr<msg::TFMessage>(bytes, "foxglove/cdr example"), m);
}

// aploop_msgs/Keyframe (ours, docs/fleet.md): uint64s after a string, a
// sequence of KeyframeFeature (doubles after uint8[32], an int32 at the end,
// so the next element pads to 8) and of MapPoint (int64 first).
TEST(CdrLayout, KeyframeIsTheLayoutOfItsMsgFiles) {
  msg::Keyframe m;
  m.header.stamp = {100, 5u};
  m.header.frame_id = "wp1/odom";
  m.robot = "wp1";
  m.session = 0x0102030405060708ull;
  m.id = 42;
  m.odom_body = {{1, 2, 3}, {0, 0, 0, 1}};
  m.body_cam = {{0.1, 0, 0.2}, {0.5, -0.5, 0.5, -0.5}};
  m.features.resize(2);
  for (int i = 0; i < 2; ++i) {
    auto& f = m.features[static_cast<std::size_t>(i)];
    f.bearing = {0.6, 0, 0.8 - i};
    for (std::size_t b = 0; b < 32; ++b) f.descriptor[b] = static_cast<std::uint8_t>(b + 32 * i);
    f.rho = 0.5 + i;
    f.rho_variance = 0.01;
    f.track_id = 7 - 8 * i;
  }
  m.map_points = {{-3, {4, 5, 6}, 0.02}};
  ExpectedCdr e;
  e.header(100, 5u, "wp1/odom").str("wp1").u64(m.session).u64(42);
  e.f64(1).f64(2).f64(3).f64(0).f64(0).f64(0).f64(1);                // odom_body
  e.f64(0.1).f64(0).f64(0.2).f64(0.5).f64(-0.5).f64(0.5).f64(-0.5);  // body_cam
  e.u32(2);
  for (const auto& f : m.features) {
    e.f64(f.bearing.x).f64(f.bearing.y).f64(f.bearing.z);
    for (std::uint8_t b : f.descriptor) e.u8(b);  // uint8[32]: no length
    e.f64(f.rho).f64(f.rho_variance).i32(f.track_id);
  }
  e.u32(1).i64(-3).f64(4).f64(5).f64(6).f64(0.02);
  // header ends at 21, robot 24..31, session 32, id 40, poses 48..159,
  // features count 160, first feature 168..243, second 248..323 (4 bytes of
  // padding after the int32), map points count 324, first point 328..367.
  ASSERT_EQ(e.bytes().size(), 4u + 368u);
  expect_on_the_wire(m, e);
  EXPECT_EQ(e.bytes().size(), cdr_size(m));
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
