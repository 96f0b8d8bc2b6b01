#pragma once
// The fields of every message, in .msg order, for code that walks messages
// generically (YAML text for the CLI). for_each_field(m, f) calls
// f(name, member) for each field, with `member` const when `m` is.

#include <type_traits>

#include "aploop/fleet/messages.hpp"

namespace aploop::fleet {

template <class M, class T>
concept MessageOf = std::is_same_v<std::remove_const_t<M>, T>;

#define APLOOP_FLEET_FIELDS(T, ...)       \
  template <MessageOf<msg::T> M, class F> \
  void for_each_field(M& m, F&& f) {      \
    __VA_ARGS__;                          \
  }

APLOOP_FLEET_FIELDS(Time, f("sec", m.sec); f("nanosec", m.nanosec))
APLOOP_FLEET_FIELDS(Header, f("stamp", m.stamp); f("frame_id", m.frame_id))
APLOOP_FLEET_FIELDS(Point, f("x", m.x); f("y", m.y); f("z", m.z))
APLOOP_FLEET_FIELDS(Quaternion, f("x", m.x); f("y", m.y); f("z", m.z); f("w", m.w))
APLOOP_FLEET_FIELDS(Vector3, f("x", m.x); f("y", m.y); f("z", m.z))
APLOOP_FLEET_FIELDS(Pose, f("position", m.position); f("orientation", m.orientation))
APLOOP_FLEET_FIELDS(PoseStamped, f("header", m.header); f("pose", m.pose))
APLOOP_FLEET_FIELDS(Twist, f("linear", m.linear); f("angular", m.angular))
APLOOP_FLEET_FIELDS(Transform, f("translation", m.translation); f("rotation", m.rotation))
APLOOP_FLEET_FIELDS(TransformStamped, f("header", m.header); f("child_frame_id", m.child_frame_id);
                    f("transform", m.transform))
APLOOP_FLEET_FIELDS(PoseWithCovariance, f("pose", m.pose); f("covariance", m.covariance))
APLOOP_FLEET_FIELDS(TwistWithCovariance, f("twist", m.twist); f("covariance", m.covariance))
APLOOP_FLEET_FIELDS(Imu, f("header", m.header); f("orientation", m.orientation);
                    f("orientation_covariance", m.orientation_covariance);
                    f("angular_velocity", m.angular_velocity);
                    f("angular_velocity_covariance", m.angular_velocity_covariance);
                    f("linear_acceleration", m.linear_acceleration);
                    f("linear_acceleration_covariance", m.linear_acceleration_covariance))
APLOOP_FLEET_FIELDS(Image, f("header", m.header); f("height", m.height); f("width", m.width);
                    f("encoding", m.encoding); f("is_bigendian", m.is_bigendian); f("step", m.step);
                    f("data", m.data))
APLOOP_FLEET_FIELDS(PointField, f("name", m.name); f("offset", m.offset); f("datatype", m.datatype);
                    f("count", m.count))
APLOOP_FLEET_FIELDS(PointCloud2, f("header", m.header); f("height", m.height); f("width", m.width);
                    f("fields", m.fields); f("is_bigendian", m.is_bigendian);
                    f("point_step", m.point_step); f("row_step", m.row_step); f("data", m.data);
                    f("is_dense", m.is_dense))
APLOOP_FLEET_FIELDS(Odometry, f("header", m.header); f("child_frame_id", m.child_frame_id);
                    f("pose", m.pose); f("twist", m.twist))
APLOOP_FLEET_FIELDS(TFMessage, f("transforms", m.transforms))

#undef APLOOP_FLEET_FIELDS

/// True for the message structs (they have fields), false for primitives.
template <class T>
concept HasFields = requires(T& m) {
  for_each_field(m, [](const char*, auto&) {});
};

}  // namespace aploop::fleet
