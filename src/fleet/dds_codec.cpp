// Field-by-field copies between fleet::msg and the idlc-generated C structs.
// Writing borrows: strings and byte buffers of the message are pointed to,
// not copied (the C sample lives only for the dds_write call, which
// serialises before returning), and sequences of structs get a temporary
// array of C structs.

#include "dds_codec.hpp"

#include <algorithm>
#include <deque>
#include <map>
#include <memory>
#include <typeindex>
#include <vector>

#include "aploop/fleet/keyframe_msg.hpp"
#include "aploop/fleet/messages.hpp"
#include "aploop_msgs.h"
#include "nav_msgs.h"
#include "sensor_msgs.h"
#include "tf2_msgs.h"

namespace aploop::fleet {
namespace {

// Keeps the temporary C arrays of one write alive until dds_write returns.
using Keep = std::deque<std::shared_ptr<void>>;

char* borrow(const std::string& s) { return const_cast<char*>(s.c_str()); }
std::string own(const char* s) { return s ? std::string(s) : std::string(); }

dds_sequence_uint8 borrow(const std::vector<std::uint8_t>& v) {
  return {static_cast<std::uint32_t>(v.size()), static_cast<std::uint32_t>(v.size()),
          const_cast<std::uint8_t*>(v.data()), false};
}
std::vector<std::uint8_t> own(const dds_sequence_uint8& s) {
  return s._length ? std::vector<std::uint8_t>(s._buffer, s._buffer + s._length)
                   : std::vector<std::uint8_t>();
}

template <std::size_t N>
void copy_array(const std::array<double, N>& a, double (&c)[N]) {
  for (std::size_t i = 0; i < N; ++i) c[i] = a[i];
}
template <std::size_t N>
void copy_array(const double (&c)[N], std::array<double, N>& a) {
  for (std::size_t i = 0; i < N; ++i) a[i] = c[i];
}

// builtin_interfaces, std_msgs
void to_c(const msg::Time& m, builtin_interfaces_msg_dds__Time_& c, Keep&) {
  c.sec = m.sec;
  c.nanosec = m.nanosec;
}
void from_c(const builtin_interfaces_msg_dds__Time_& c, msg::Time& m) {
  m.sec = c.sec;
  m.nanosec = c.nanosec;
}
void to_c(const msg::Header& m, std_msgs_msg_dds__Header_& c, Keep& k) {
  to_c(m.stamp, c.stamp, k);
  c.frame_id = borrow(m.frame_id);
}
void from_c(const std_msgs_msg_dds__Header_& c, msg::Header& m) {
  from_c(c.stamp, m.stamp);
  m.frame_id = own(c.frame_id);
}

// geometry_msgs
void to_c(const msg::Point& m, geometry_msgs_msg_dds__Point_& c, Keep&) {
  c.x = m.x;
  c.y = m.y;
  c.z = m.z;
}
void from_c(const geometry_msgs_msg_dds__Point_& c, msg::Point& m) {
  m.x = c.x;
  m.y = c.y;
  m.z = c.z;
}
void to_c(const msg::Vector3& m, geometry_msgs_msg_dds__Vector3_& c, Keep&) {
  c.x = m.x;
  c.y = m.y;
  c.z = m.z;
}
void from_c(const geometry_msgs_msg_dds__Vector3_& c, msg::Vector3& m) {
  m.x = c.x;
  m.y = c.y;
  m.z = c.z;
}
void to_c(const msg::Quaternion& m, geometry_msgs_msg_dds__Quaternion_& c, Keep&) {
  c.x = m.x;
  c.y = m.y;
  c.z = m.z;
  c.w = m.w;
}
void from_c(const geometry_msgs_msg_dds__Quaternion_& c, msg::Quaternion& m) {
  m.x = c.x;
  m.y = c.y;
  m.z = c.z;
  m.w = c.w;
}
void to_c(const msg::Pose& m, geometry_msgs_msg_dds__Pose_& c, Keep& k) {
  to_c(m.position, c.position, k);
  to_c(m.orientation, c.orientation, k);
}
void from_c(const geometry_msgs_msg_dds__Pose_& c, msg::Pose& m) {
  from_c(c.position, m.position);
  from_c(c.orientation, m.orientation);
}
void to_c(const msg::PoseStamped& m, geometry_msgs_msg_dds__PoseStamped_& c, Keep& k) {
  to_c(m.header, c.header, k);
  to_c(m.pose, c.pose, k);
}
void from_c(const geometry_msgs_msg_dds__PoseStamped_& c, msg::PoseStamped& m) {
  from_c(c.header, m.header);
  from_c(c.pose, m.pose);
}
void to_c(const msg::Twist& m, geometry_msgs_msg_dds__Twist_& c, Keep& k) {
  to_c(m.linear, c.linear, k);
  to_c(m.angular, c.angular, k);
}
void from_c(const geometry_msgs_msg_dds__Twist_& c, msg::Twist& m) {
  from_c(c.linear, m.linear);
  from_c(c.angular, m.angular);
}
void to_c(const msg::Transform& m, geometry_msgs_msg_dds__Transform_& c, Keep& k) {
  to_c(m.translation, c.translation, k);
  to_c(m.rotation, c.rotation, k);
}
void from_c(const geometry_msgs_msg_dds__Transform_& c, msg::Transform& m) {
  from_c(c.translation, m.translation);
  from_c(c.rotation, m.rotation);
}
void to_c(const msg::TransformStamped& m, geometry_msgs_msg_dds__TransformStamped_& c, Keep& k) {
  to_c(m.header, c.header, k);
  c.child_frame_id = borrow(m.child_frame_id);
  to_c(m.transform, c.transform, k);
}
void from_c(const geometry_msgs_msg_dds__TransformStamped_& c, msg::TransformStamped& m) {
  from_c(c.header, m.header);
  m.child_frame_id = own(c.child_frame_id);
  from_c(c.transform, m.transform);
}
void to_c(const msg::PoseWithCovariance& m, geometry_msgs_msg_dds__PoseWithCovariance_& c,
          Keep& k) {
  to_c(m.pose, c.pose, k);
  copy_array(m.covariance, c.covariance);
}
void from_c(const geometry_msgs_msg_dds__PoseWithCovariance_& c, msg::PoseWithCovariance& m) {
  from_c(c.pose, m.pose);
  copy_array(c.covariance, m.covariance);
}
void to_c(const msg::TwistWithCovariance& m, geometry_msgs_msg_dds__TwistWithCovariance_& c,
          Keep& k) {
  to_c(m.twist, c.twist, k);
  copy_array(m.covariance, c.covariance);
}
void from_c(const geometry_msgs_msg_dds__TwistWithCovariance_& c, msg::TwistWithCovariance& m) {
  from_c(c.twist, m.twist);
  copy_array(c.covariance, m.covariance);
}

// sensor_msgs
void to_c(const msg::Imu& m, sensor_msgs_msg_dds__Imu_& c, Keep& k) {
  to_c(m.header, c.header, k);
  to_c(m.orientation, c.orientation, k);
  copy_array(m.orientation_covariance, c.orientation_covariance);
  to_c(m.angular_velocity, c.angular_velocity, k);
  copy_array(m.angular_velocity_covariance, c.angular_velocity_covariance);
  to_c(m.linear_acceleration, c.linear_acceleration, k);
  copy_array(m.linear_acceleration_covariance, c.linear_acceleration_covariance);
}
void from_c(const sensor_msgs_msg_dds__Imu_& c, msg::Imu& m) {
  from_c(c.header, m.header);
  from_c(c.orientation, m.orientation);
  copy_array(c.orientation_covariance, m.orientation_covariance);
  from_c(c.angular_velocity, m.angular_velocity);
  copy_array(c.angular_velocity_covariance, m.angular_velocity_covariance);
  from_c(c.linear_acceleration, m.linear_acceleration);
  copy_array(c.linear_acceleration_covariance, m.linear_acceleration_covariance);
}
void to_c(const msg::Image& m, sensor_msgs_msg_dds__Image_& c, Keep& k) {
  to_c(m.header, c.header, k);
  c.height = m.height;
  c.width = m.width;
  c.encoding = borrow(m.encoding);
  c.is_bigendian = m.is_bigendian;
  c.step = m.step;
  c.data = borrow(m.data);
}
void from_c(const sensor_msgs_msg_dds__Image_& c, msg::Image& m) {
  from_c(c.header, m.header);
  m.height = c.height;
  m.width = c.width;
  m.encoding = own(c.encoding);
  m.is_bigendian = c.is_bigendian;
  m.step = c.step;
  m.data = own(c.data);
}
void to_c(const msg::PointField& m, sensor_msgs_msg_dds__PointField_& c, Keep&) {
  c.name = borrow(m.name);
  c.offset = m.offset;
  c.datatype = m.datatype;
  c.count = m.count;
}
void from_c(const sensor_msgs_msg_dds__PointField_& c, msg::PointField& m) {
  m.name = own(c.name);
  m.offset = c.offset;
  m.datatype = c.datatype;
  m.count = c.count;
}

// aploop_msgs (ours): a keyframe's elements
void to_c(const msg::KeyframeFeature& m, aploop_msgs_msg_dds__KeyframeFeature_& c, Keep& k) {
  to_c(m.bearing, c.bearing, k);
  std::copy(m.descriptor.begin(), m.descriptor.end(), c.descriptor);
  c.rho = m.rho;
  c.rho_variance = m.rho_variance;
  c.track_id = m.track_id;
}
void from_c(const aploop_msgs_msg_dds__KeyframeFeature_& c, msg::KeyframeFeature& m) {
  from_c(c.bearing, m.bearing);
  std::copy(std::begin(c.descriptor), std::end(c.descriptor), m.descriptor.begin());
  m.rho = c.rho;
  m.rho_variance = c.rho_variance;
  m.track_id = c.track_id;
}
void to_c(const msg::MapPoint& m, aploop_msgs_msg_dds__MapPoint_& c, Keep& k) {
  c.id = m.id;
  to_c(m.position, c.position, k);
  c.sigma = m.sigma;
}
void from_c(const aploop_msgs_msg_dds__MapPoint_& c, msg::MapPoint& m) {
  m.id = c.id;
  from_c(c.position, m.position);
  m.sigma = c.sigma;
}
// A sequence of structs: a temporary C array kept in `k`.
template <class M, class CSeq>
void to_c_sequence(const std::vector<M>& v, CSeq& seq, Keep& k) {
  using CElem = std::remove_pointer_t<decltype(seq._buffer)>;
  auto array = std::make_shared<std::vector<CElem>>(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) to_c(v[i], (*array)[i], k);
  seq._maximum = seq._length = static_cast<std::uint32_t>(v.size());
  seq._buffer = array->data();
  seq._release = false;
  k.push_back(std::move(array));
}
template <class M, class CSeq>
void from_c_sequence(const CSeq& seq, std::vector<M>& v) {
  v.resize(seq._length);
  for (std::uint32_t i = 0; i < seq._length; ++i) from_c(seq._buffer[i], v[i]);
}

void to_c(const msg::PointCloud2& m, sensor_msgs_msg_dds__PointCloud2_& c, Keep& k) {
  to_c(m.header, c.header, k);
  c.height = m.height;
  c.width = m.width;
  to_c_sequence(m.fields, c.fields, k);
  c.is_bigendian = m.is_bigendian;
  c.point_step = m.point_step;
  c.row_step = m.row_step;
  c.data = borrow(m.data);
  c.is_dense = m.is_dense;
}
void from_c(const sensor_msgs_msg_dds__PointCloud2_& c, msg::PointCloud2& m) {
  from_c(c.header, m.header);
  m.height = c.height;
  m.width = c.width;
  from_c_sequence(c.fields, m.fields);
  m.is_bigendian = c.is_bigendian;
  m.point_step = c.point_step;
  m.row_step = c.row_step;
  m.data = own(c.data);
  m.is_dense = c.is_dense;
}

// nav_msgs, tf2_msgs
void to_c(const msg::Odometry& m, nav_msgs_msg_dds__Odometry_& c, Keep& k) {
  to_c(m.header, c.header, k);
  c.child_frame_id = borrow(m.child_frame_id);
  to_c(m.pose, c.pose, k);
  to_c(m.twist, c.twist, k);
}
void from_c(const nav_msgs_msg_dds__Odometry_& c, msg::Odometry& m) {
  from_c(c.header, m.header);
  m.child_frame_id = own(c.child_frame_id);
  from_c(c.pose, m.pose);
  from_c(c.twist, m.twist);
}
void to_c(const msg::TFMessage& m, tf2_msgs_msg_dds__TFMessage_& c, Keep& k) {
  to_c_sequence(m.transforms, c.transforms, k);
}
void from_c(const tf2_msgs_msg_dds__TFMessage_& c, msg::TFMessage& m) {
  from_c_sequence(c.transforms, m.transforms);
}

// aploop_msgs (ours): the keyframe
void to_c(const msg::Keyframe& m, aploop_msgs_msg_dds__Keyframe_& c, Keep& k) {
  to_c(m.header, c.header, k);
  c.robot = borrow(m.robot);
  c.session = m.session;
  c.id = m.id;
  to_c(m.odom_body, c.odom_body, k);
  to_c(m.body_cam, c.body_cam, k);
  to_c_sequence(m.features, c.features, k);
  to_c_sequence(m.map_points, c.map_points, k);
}
void from_c(const aploop_msgs_msg_dds__Keyframe_& c, msg::Keyframe& m) {
  from_c(c.header, m.header);
  m.robot = own(c.robot);
  m.session = c.session;
  m.id = c.id;
  from_c(c.odom_body, m.odom_body);
  from_c(c.body_cam, m.body_cam);
  from_c_sequence(c.features, m.features);
  from_c_sequence(c.map_points, m.map_points);
}

template <class M, class C>
dds_return_t write_as(dds_entity_t writer, const void* message) {
  C c{};
  Keep keep;
  to_c(*static_cast<const M*>(message), c, keep);
  return dds_write(writer, &c);
}

template <class M, class C>
void deliver_as(const void* sample, const std::function<void(const void*)>& sink) {
  M m;
  from_c(*static_cast<const C*>(sample), m);
  sink(&m);
}

template <class M, class C>
std::pair<std::type_index, DdsCodec> codec(const dds_topic_descriptor_t& d) {
  return {std::type_index(typeid(M)), DdsCodec{&d, &write_as<M, C>, &deliver_as<M, C>}};
}

const std::map<std::type_index, DdsCodec>& codecs() {
  static const std::map<std::type_index, DdsCodec> all{
      codec<msg::Time, builtin_interfaces_msg_dds__Time_>(builtin_interfaces_msg_dds__Time__desc),
      codec<msg::Header, std_msgs_msg_dds__Header_>(std_msgs_msg_dds__Header__desc),
      codec<msg::Point, geometry_msgs_msg_dds__Point_>(geometry_msgs_msg_dds__Point__desc),
      codec<msg::Quaternion, geometry_msgs_msg_dds__Quaternion_>(
          geometry_msgs_msg_dds__Quaternion__desc),
      codec<msg::Vector3, geometry_msgs_msg_dds__Vector3_>(geometry_msgs_msg_dds__Vector3__desc),
      codec<msg::Pose, geometry_msgs_msg_dds__Pose_>(geometry_msgs_msg_dds__Pose__desc),
      codec<msg::PoseStamped, geometry_msgs_msg_dds__PoseStamped_>(
          geometry_msgs_msg_dds__PoseStamped__desc),
      codec<msg::Twist, geometry_msgs_msg_dds__Twist_>(geometry_msgs_msg_dds__Twist__desc),
      codec<msg::Transform, geometry_msgs_msg_dds__Transform_>(
          geometry_msgs_msg_dds__Transform__desc),
      codec<msg::TransformStamped, geometry_msgs_msg_dds__TransformStamped_>(
          geometry_msgs_msg_dds__TransformStamped__desc),
      codec<msg::PoseWithCovariance, geometry_msgs_msg_dds__PoseWithCovariance_>(
          geometry_msgs_msg_dds__PoseWithCovariance__desc),
      codec<msg::TwistWithCovariance, geometry_msgs_msg_dds__TwistWithCovariance_>(
          geometry_msgs_msg_dds__TwistWithCovariance__desc),
      codec<msg::Imu, sensor_msgs_msg_dds__Imu_>(sensor_msgs_msg_dds__Imu__desc),
      codec<msg::Image, sensor_msgs_msg_dds__Image_>(sensor_msgs_msg_dds__Image__desc),
      codec<msg::PointField, sensor_msgs_msg_dds__PointField_>(
          sensor_msgs_msg_dds__PointField__desc),
      codec<msg::PointCloud2, sensor_msgs_msg_dds__PointCloud2_>(
          sensor_msgs_msg_dds__PointCloud2__desc),
      codec<msg::Odometry, nav_msgs_msg_dds__Odometry_>(nav_msgs_msg_dds__Odometry__desc),
      codec<msg::TFMessage, tf2_msgs_msg_dds__TFMessage_>(tf2_msgs_msg_dds__TFMessage__desc),
      codec<msg::Keyframe, aploop_msgs_msg_dds__Keyframe_>(aploop_msgs_msg_dds__Keyframe__desc),
  };
  return all;
}

}  // namespace

const DdsCodec* find_dds_codec(const std::type_info& type) {
  const auto& all = codecs();
  const auto it = all.find(std::type_index(type));
  return it == all.end() ? nullptr : &it->second;
}

}  // namespace aploop::fleet
