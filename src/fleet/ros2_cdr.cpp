#include "aploop/fleet/ros2_cdr.hpp"

#include "aploop/fleet/cdr.hpp"

namespace aploop::fleet {
namespace {

// Lower bounds of an element's encoded size, for sequence-length checks.
constexpr std::size_t kMinTransformStamped = 4 + 4 + 4 + 4 + 7 * 8;
constexpr std::size_t kMinPointField = 4 + 4 + 1 + 4;

// One put/get pair per message, field by field in .msg order.
void put(CdrWriter& w, const msg::Time& m) {
  w.i32(m.sec);
  w.u32(m.nanosec);
}
void get(CdrReader& r, msg::Time& m) {
  m.sec = r.i32("stamp.sec");
  m.nanosec = r.u32("stamp.nanosec");
}
void put(CdrWriter& w, const msg::Header& m) {
  put(w, m.stamp);
  w.string(m.frame_id);
}
void get(CdrReader& r, msg::Header& m) {
  get(r, m.stamp);
  m.frame_id = r.string("header.frame_id");
}
template <class V>
void put_xyz(CdrWriter& w, const V& m) {
  w.f64(m.x);
  w.f64(m.y);
  w.f64(m.z);
}
template <class V>
void get_xyz(CdrReader& r, V& m, std::string_view field) {
  m.x = r.f64(field);
  m.y = r.f64(field);
  m.z = r.f64(field);
}
void put(CdrWriter& w, const msg::Point& m) { put_xyz(w, m); }
void get(CdrReader& r, msg::Point& m) { get_xyz(r, m, "point"); }
void put(CdrWriter& w, const msg::Vector3& m) { put_xyz(w, m); }
void get(CdrReader& r, msg::Vector3& m) { get_xyz(r, m, "vector3"); }
void put(CdrWriter& w, const msg::Quaternion& m) {
  put_xyz(w, m);
  w.f64(m.w);
}
void get(CdrReader& r, msg::Quaternion& m) {
  get_xyz(r, m, "quaternion");
  m.w = r.f64("quaternion.w");
}
void put(CdrWriter& w, const msg::Pose& m) {
  put(w, m.position);
  put(w, m.orientation);
}
void get(CdrReader& r, msg::Pose& m) {
  get(r, m.position);
  get(r, m.orientation);
}
void put(CdrWriter& w, const msg::PoseStamped& m) {
  put(w, m.header);
  put(w, m.pose);
}
void get(CdrReader& r, msg::PoseStamped& m) {
  get(r, m.header);
  get(r, m.pose);
}
void put(CdrWriter& w, const msg::Twist& m) {
  put(w, m.linear);
  put(w, m.angular);
}
void get(CdrReader& r, msg::Twist& m) {
  get(r, m.linear);
  get(r, m.angular);
}
void put(CdrWriter& w, const msg::Transform& m) {
  put(w, m.translation);
  put(w, m.rotation);
}
void get(CdrReader& r, msg::Transform& m) {
  get(r, m.translation);
  get(r, m.rotation);
}
void put(CdrWriter& w, const msg::TransformStamped& m) {
  put(w, m.header);
  w.string(m.child_frame_id);
  put(w, m.transform);
}
void get(CdrReader& r, msg::TransformStamped& m) {
  get(r, m.header);
  m.child_frame_id = r.string("child_frame_id");
  get(r, m.transform);
}
template <std::size_t N>
void put(CdrWriter& w, const std::array<double, N>& a) {
  for (const double v : a) w.f64(v);
}
template <std::size_t N>
void get(CdrReader& r, std::array<double, N>& a, std::string_view field) {
  for (double& v : a) v = r.f64(field);
}
void put(CdrWriter& w, const msg::PoseWithCovariance& m) {
  put(w, m.pose);
  put(w, m.covariance);
}
void get(CdrReader& r, msg::PoseWithCovariance& m) {
  get(r, m.pose);
  get(r, m.covariance, "pose.covariance");
}
void put(CdrWriter& w, const msg::TwistWithCovariance& m) {
  put(w, m.twist);
  put(w, m.covariance);
}
void get(CdrReader& r, msg::TwistWithCovariance& m) {
  get(r, m.twist);
  get(r, m.covariance, "twist.covariance");
}
void put(CdrWriter& w, const msg::Imu& m) {
  put(w, m.header);
  put(w, m.orientation);
  put(w, m.orientation_covariance);
  put(w, m.angular_velocity);
  put(w, m.angular_velocity_covariance);
  put(w, m.linear_acceleration);
  put(w, m.linear_acceleration_covariance);
}
void get(CdrReader& r, msg::Imu& m) {
  get(r, m.header);
  get(r, m.orientation);
  get(r, m.orientation_covariance, "orientation_covariance");
  get(r, m.angular_velocity);
  get(r, m.angular_velocity_covariance, "angular_velocity_covariance");
  get(r, m.linear_acceleration);
  get(r, m.linear_acceleration_covariance, "linear_acceleration_covariance");
}
void put(CdrWriter& w, const msg::Image& m) {
  put(w, m.header);
  w.u32(m.height);
  w.u32(m.width);
  w.string(m.encoding);
  w.u8(m.is_bigendian);
  w.u32(m.step);
  w.sequence_size(m.data.size());
  w.octets(m.data);
}
void get(CdrReader& r, msg::Image& m) {
  get(r, m.header);
  m.height = r.u32("height");
  m.width = r.u32("width");
  m.encoding = r.string("encoding");
  m.is_bigendian = r.u8("is_bigendian");
  m.step = r.u32("step");
  m.data = r.octets("data", r.sequence_size("data", 1));
}
void put(CdrWriter& w, const msg::PointField& m) {
  w.string(m.name);
  w.u32(m.offset);
  w.u8(m.datatype);
  w.u32(m.count);
}
void get(CdrReader& r, msg::PointField& m) {
  m.name = r.string("fields.name");
  m.offset = r.u32("fields.offset");
  m.datatype = r.u8("fields.datatype");
  m.count = r.u32("fields.count");
}
void put(CdrWriter& w, const msg::PointCloud2& m) {
  put(w, m.header);
  w.u32(m.height);
  w.u32(m.width);
  w.sequence_size(m.fields.size());
  for (const auto& f : m.fields) put(w, f);
  w.boolean(m.is_bigendian);
  w.u32(m.point_step);
  w.u32(m.row_step);
  w.sequence_size(m.data.size());
  w.octets(m.data);
  w.boolean(m.is_dense);
}
void get(CdrReader& r, msg::PointCloud2& m) {
  get(r, m.header);
  m.height = r.u32("height");
  m.width = r.u32("width");
  m.fields.resize(r.sequence_size("fields", kMinPointField));
  for (auto& f : m.fields) get(r, f);
  m.is_bigendian = r.boolean("is_bigendian");
  m.point_step = r.u32("point_step");
  m.row_step = r.u32("row_step");
  m.data = r.octets("data", r.sequence_size("data", 1));
  m.is_dense = r.boolean("is_dense");
}
void put(CdrWriter& w, const msg::Odometry& m) {
  put(w, m.header);
  w.string(m.child_frame_id);
  put(w, m.pose);
  put(w, m.twist);
}
void get(CdrReader& r, msg::Odometry& m) {
  get(r, m.header);
  m.child_frame_id = r.string("child_frame_id");
  get(r, m.pose);
  get(r, m.twist);
}
void put(CdrWriter& w, const msg::TFMessage& m) {
  w.sequence_size(m.transforms.size());
  for (const auto& t : m.transforms) put(w, t);
}
void get(CdrReader& r, msg::TFMessage& m) {
  m.transforms.resize(r.sequence_size("transforms", kMinTransformStamped));
  for (auto& t : m.transforms) get(r, t);
}

}  // namespace

template <class T>
std::vector<std::uint8_t> to_cdr(const T& message) {
  CdrWriter w;
  put(w, message);
  return w.take();
}

template <class T>
T from_cdr(std::span<const std::uint8_t> sample, std::string_view what) {
  CdrReader r(sample, std::string(what));
  T m;
  get(r, m);
  r.finish();
  return m;
}

#define APLOOP_FLEET_CDR(T)                                         \
  template std::vector<std::uint8_t> to_cdr<msg::T>(const msg::T&); \
  template msg::T from_cdr<msg::T>(std::span<const std::uint8_t>, std::string_view)
APLOOP_FLEET_CDR(Time);
APLOOP_FLEET_CDR(Header);
APLOOP_FLEET_CDR(Point);
APLOOP_FLEET_CDR(Quaternion);
APLOOP_FLEET_CDR(Vector3);
APLOOP_FLEET_CDR(Pose);
APLOOP_FLEET_CDR(PoseStamped);
APLOOP_FLEET_CDR(Twist);
APLOOP_FLEET_CDR(Transform);
APLOOP_FLEET_CDR(TransformStamped);
APLOOP_FLEET_CDR(PoseWithCovariance);
APLOOP_FLEET_CDR(TwistWithCovariance);
APLOOP_FLEET_CDR(Imu);
APLOOP_FLEET_CDR(Image);
APLOOP_FLEET_CDR(PointField);
APLOOP_FLEET_CDR(PointCloud2);
APLOOP_FLEET_CDR(Odometry);
APLOOP_FLEET_CDR(TFMessage);
#undef APLOOP_FLEET_CDR

}  // namespace aploop::fleet
