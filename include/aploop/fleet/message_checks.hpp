#pragma once
// What a received message must satisfy before a robot acts on it: finite
// numbers, unit quaternions, covariances that are covariances (finite,
// symmetric, positive semi-definite; ROS's "-1 in the first element: not
// provided" is accepted), and buffers whose sizes match their headers. A
// robot that sends a NaN pose or a broken map must not break the others:
// subscriptions drop such samples, count them and say once who sent them
// (transport.hpp).

#include <string>

#include "aploop/fleet/messages.hpp"

namespace aploop::fleet {

/// "" when the message is sound, else the first problem
/// ("pose: position is not finite").
std::string message_problem(const msg::Time& m);
std::string message_problem(const msg::Header& m);
std::string message_problem(const msg::Point& m);
std::string message_problem(const msg::Quaternion& m);
std::string message_problem(const msg::Vector3& m);
std::string message_problem(const msg::Pose& m);
std::string message_problem(const msg::PoseStamped& m);
std::string message_problem(const msg::Twist& m);
std::string message_problem(const msg::Transform& m);
std::string message_problem(const msg::TransformStamped& m);
std::string message_problem(const msg::PoseWithCovariance& m);
std::string message_problem(const msg::TwistWithCovariance& m);
std::string message_problem(const msg::Imu& m);
std::string message_problem(const msg::Image& m);
std::string message_problem(const msg::PointField& m);
std::string message_problem(const msg::PointCloud2& m);
std::string message_problem(const msg::Odometry& m);
std::string message_problem(const msg::TFMessage& m);

}  // namespace aploop::fleet
