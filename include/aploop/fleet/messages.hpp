#pragma once
// ROS 2 messages as plain C++ structs, field by field as in the public .msg
// definitions (ros2/common_interfaces, ros2/rcl_interfaces, ros2/geometry2),
// so that a value here maps one to one onto the CDR bytes a ROS 2 node sends
// and receives. Field names, order and widths follow the .msg files; defaults
// follow their default values (a Quaternion starts as the identity, w = 1, as
// geometry_msgs/Quaternion.msg declares). No middleware types appear here:
// the DDS conversions live in src/fleet/dds_*.cpp, the CDR encoder and the
// MCAP recorder work from these structs alone.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace aploop::fleet::msg {

// builtin_interfaces/msg/Time
struct Time {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  friend bool operator==(const Time&, const Time&) = default;
};

// std_msgs/msg/Header
struct Header {
  Time stamp;
  std::string frame_id;
  friend bool operator==(const Header&, const Header&) = default;
};

// geometry_msgs/msg/Point
struct Point {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  friend bool operator==(const Point&, const Point&) = default;
};

// geometry_msgs/msg/Quaternion
struct Quaternion {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double w = 1.0;
  friend bool operator==(const Quaternion&, const Quaternion&) = default;
};

// geometry_msgs/msg/Vector3
struct Vector3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  friend bool operator==(const Vector3&, const Vector3&) = default;
};

// geometry_msgs/msg/Pose
struct Pose {
  Point position;
  Quaternion orientation;
  friend bool operator==(const Pose&, const Pose&) = default;
};

// geometry_msgs/msg/PoseStamped
struct PoseStamped {
  Header header;
  Pose pose;
  friend bool operator==(const PoseStamped&, const PoseStamped&) = default;
};

// geometry_msgs/msg/Twist
struct Twist {
  Vector3 linear;
  Vector3 angular;
  friend bool operator==(const Twist&, const Twist&) = default;
};

// geometry_msgs/msg/Transform
struct Transform {
  Vector3 translation;
  Quaternion rotation;
  friend bool operator==(const Transform&, const Transform&) = default;
};

// geometry_msgs/msg/TransformStamped
struct TransformStamped {
  Header header;
  std::string child_frame_id;
  Transform transform;
  friend bool operator==(const TransformStamped&, const TransformStamped&) = default;
};

// geometry_msgs/msg/PoseWithCovariance: row-major 6x6 over
// (x, y, z, rotation about X, Y, Z).
struct PoseWithCovariance {
  Pose pose;
  std::array<double, 36> covariance{};
  friend bool operator==(const PoseWithCovariance&, const PoseWithCovariance&) = default;
};

// geometry_msgs/msg/TwistWithCovariance
struct TwistWithCovariance {
  Twist twist;
  std::array<double, 36> covariance{};
  friend bool operator==(const TwistWithCovariance&, const TwistWithCovariance&) = default;
};

// sensor_msgs/msg/Imu: row-major 3x3 covariances; element 0 = -1 means "this
// quantity is not provided" (the .msg file's convention).
struct Imu {
  Header header;
  Quaternion orientation;
  std::array<double, 9> orientation_covariance{};
  Vector3 angular_velocity;
  std::array<double, 9> angular_velocity_covariance{};
  Vector3 linear_acceleration;
  std::array<double, 9> linear_acceleration_covariance{};
  friend bool operator==(const Imu&, const Imu&) = default;
};

// sensor_msgs/msg/Image
struct Image {
  Header header;
  std::uint32_t height = 0;
  std::uint32_t width = 0;
  std::string encoding;  ///< "rgb8", "mono8", ... (sensor_msgs/image_encodings.hpp)
  std::uint8_t is_bigendian = 0;
  std::uint32_t step = 0;  ///< Row length in bytes.
  std::vector<std::uint8_t> data;
  friend bool operator==(const Image&, const Image&) = default;
};

// sensor_msgs/msg/PointField
struct PointField {
  // The .msg file's datatype constants.
  static constexpr std::uint8_t INT8 = 1;
  static constexpr std::uint8_t UINT8 = 2;
  static constexpr std::uint8_t INT16 = 3;
  static constexpr std::uint8_t UINT16 = 4;
  static constexpr std::uint8_t INT32 = 5;
  static constexpr std::uint8_t UINT32 = 6;
  static constexpr std::uint8_t FLOAT32 = 7;
  static constexpr std::uint8_t FLOAT64 = 8;

  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;
  std::uint32_t count = 0;
  friend bool operator==(const PointField&, const PointField&) = default;
};

// sensor_msgs/msg/PointCloud2
struct PointCloud2 {
  Header header;
  std::uint32_t height = 0;
  std::uint32_t width = 0;
  std::vector<PointField> fields;
  bool is_bigendian = false;
  std::uint32_t point_step = 0;
  std::uint32_t row_step = 0;
  std::vector<std::uint8_t> data;
  bool is_dense = false;
  friend bool operator==(const PointCloud2&, const PointCloud2&) = default;
};

// nav_msgs/msg/Odometry
struct Odometry {
  Header header;
  std::string child_frame_id;
  PoseWithCovariance pose;
  TwistWithCovariance twist;
  friend bool operator==(const Odometry&, const Odometry&) = default;
};

// tf2_msgs/msg/TFMessage
struct TFMessage {
  std::vector<TransformStamped> transforms;
  friend bool operator==(const TFMessage&, const TFMessage&) = default;
};

}  // namespace aploop::fleet::msg

namespace aploop::fleet {

/// The two names of a ROS 2 message type: the DDS type name that
/// rmw_cyclonedds_cpp registers ("geometry_msgs::msg::dds_::PoseStamped_")
/// and the name ROS 2 tools print ("geometry_msgs/msg/PoseStamped").
struct Ros2TypeName {
  std::string_view dds;
  std::string_view ros;
};

/// Specialised for every message in aploop::fleet::msg; a type without a
/// specialisation is not a ROS 2 message and does not compile.
template <class T>
struct Ros2Type;

#define APLOOP_FLEET_ROS2_TYPE(T, PKG)                                              \
  template <>                                                                       \
  struct Ros2Type<msg::T> {                                                         \
    static constexpr Ros2TypeName name{PKG "::msg::dds_::" #T "_", PKG "/msg/" #T}; \
  }

APLOOP_FLEET_ROS2_TYPE(Time, "builtin_interfaces");
APLOOP_FLEET_ROS2_TYPE(Header, "std_msgs");
APLOOP_FLEET_ROS2_TYPE(Point, "geometry_msgs");
APLOOP_FLEET_ROS2_TYPE(Quaternion, "geometry_msgs");
APLOOP_FLEET_ROS2_TYPE(Vector3, "geometry_msgs");
APLOOP_FLEET_ROS2_TYPE(Pose, "geometry_msgs");
APLOOP_FLEET_ROS2_TYPE(PoseStamped, "geometry_msgs");
APLOOP_FLEET_ROS2_TYPE(Twist, "geometry_msgs");
APLOOP_FLEET_ROS2_TYPE(Transform, "geometry_msgs");
APLOOP_FLEET_ROS2_TYPE(TransformStamped, "geometry_msgs");
APLOOP_FLEET_ROS2_TYPE(PoseWithCovariance, "geometry_msgs");
APLOOP_FLEET_ROS2_TYPE(TwistWithCovariance, "geometry_msgs");
APLOOP_FLEET_ROS2_TYPE(Imu, "sensor_msgs");
APLOOP_FLEET_ROS2_TYPE(Image, "sensor_msgs");
APLOOP_FLEET_ROS2_TYPE(PointField, "sensor_msgs");
APLOOP_FLEET_ROS2_TYPE(PointCloud2, "sensor_msgs");
APLOOP_FLEET_ROS2_TYPE(Odometry, "nav_msgs");
APLOOP_FLEET_ROS2_TYPE(TFMessage, "tf2_msgs");

#undef APLOOP_FLEET_ROS2_TYPE

/// The DDS and ROS 2 names of message type T.
template <class T>
constexpr Ros2TypeName ros2_type_name() {
  return Ros2Type<T>::name;
}

}  // namespace aploop::fleet
