#include "aploop/fleet/keyframe_msg.hpp"

#include "aploop/fleet/ros2_bag.hpp"
#include "aploop/fleet/ros2_convert.hpp"

namespace aploop::fleet {
namespace {

constexpr std::string_view kSuffix = "/keyframes";

}  // namespace

Qos keyframe_qos() { return {Reliability::kReliable, 100, Durability::kTransientLocal}; }

std::string keyframe_topic(std::string_view robot) {
  return "/" + std::string(robot) + std::string(kSuffix);
}

std::string keyframe_topic_robot(std::string_view topic) {
  // Exactly "/<one name token>/keyframes": a robot's own namespace.
  if (topic.size() <= kSuffix.size() + 1 || topic.front() != '/' || !topic.ends_with(kSuffix))
    return "";
  const std::string_view robot = topic.substr(1, topic.size() - kSuffix.size() - 1);
  if (robot.empty() || robot.find('/') != std::string_view::npos) return "";
  return std::string(robot);
}

std::size_t cdr_size(const msg::Keyframe& m) {
  // XCDR1: each primitive aligned to its size, counted from after the
  // encapsulation header; strings are a uint32 length (with the NUL) and
  // the bytes; sequences a uint32 count and the elements.
  std::size_t o = 0;
  const auto prim = [&o](std::size_t size, std::size_t count = 1) {
    o = (o + size - 1) / size * size + size * count;
  };
  const auto str = [&](const std::string& s) {
    prim(4);
    o += s.size() + 1;
  };
  prim(4, 2);  // stamp
  str(m.header.frame_id);
  str(m.robot);
  prim(8, 2);      // session, id
  prim(8, 7 * 2);  // two poses
  prim(4);
  for (std::size_t i = 0; i < m.features.size(); ++i) {
    prim(8, 3);  // bearing
    o += 32;     // descriptor
    prim(8, 2);  // rho, rho_variance
    prim(4);     // track_id
  }
  prim(4);
  for (std::size_t i = 0; i < m.map_points.size(); ++i) {
    prim(8);     // id
    prim(8, 3);  // position
    prim(8);     // sigma
  }
  return 4 + (o + 3) / 4 * 4;  // padded to 4, as Cyclone sends it
}

msg::Keyframe to_message(const Keyframe& kf) {
  msg::Keyframe m;
  m.header.stamp = to_ros_time(kf.stamp);
  m.header.frame_id = kf.robot + "/odom";
  m.robot = kf.robot;
  m.session = kf.session;
  m.id = kf.id;
  m.odom_body = to_ros_pose(kf.T_odom_body);
  m.body_cam = to_ros_pose(kf.T_body_cam);
  m.features.reserve(kf.features.size());
  for (const KeyframeFeature& f : kf.features) {
    msg::KeyframeFeature o;
    o.bearing = {f.bearing.x(), f.bearing.y(), f.bearing.z()};
    o.descriptor = f.descriptor;
    o.rho = f.rho;
    o.rho_variance = f.rho_variance;
    o.track_id = f.track_id;
    m.features.push_back(o);
  }
  m.map_points.reserve(kf.map_points.size());
  for (const MapPoint& p : kf.map_points)
    m.map_points.push_back({p.id, {p.position.x(), p.position.y(), p.position.z()}, p.sigma});
  return m;
}

Keyframe from_message(const msg::Keyframe& m) {
  Keyframe kf;
  kf.robot = m.robot;
  kf.session = m.session;
  kf.id = m.id;
  kf.stamp = static_cast<double>(m.header.stamp.sec) + m.header.stamp.nanosec * 1e-9;
  kf.T_odom_body = from_ros_pose(m.odom_body);
  kf.T_body_cam = from_ros_pose(m.body_cam);
  kf.features.reserve(m.features.size());
  for (const msg::KeyframeFeature& f : m.features) {
    KeyframeFeature o;
    o.bearing = {f.bearing.x, f.bearing.y, f.bearing.z};
    o.descriptor = f.descriptor;
    o.rho = f.rho;
    o.rho_variance = f.rho_variance;
    o.track_id = f.track_id;
    kf.features.push_back(o);
  }
  kf.map_points.reserve(m.map_points.size());
  for (const msg::MapPoint& p : m.map_points)
    kf.map_points.push_back({p.id, {p.position.x, p.position.y, p.position.z}, p.sigma});
  return kf;
}

namespace msg {

std::string message_problem(const Keyframe& m) {
  // The poses first: from_message() normalises quaternions, which would
  // hide a broken one from Keyframe::validate().
  if (std::string p = pose_problem(m.odom_body); !p.empty()) return "odom_body: " + p;
  if (std::string p = pose_problem(m.body_cam); !p.empty()) return "body_cam: " + p;
  if (m.header.stamp.nanosec >= 1'000'000'000u) return "header.stamp: nanosec >= 1e9";
  return from_message(m).validate();
}

}  // namespace msg
}  // namespace aploop::fleet
