#pragma once
// Conversions between aploop's Eigen types and the ROS 2 messages, with the
// ROS conventions: quaternions (x, y, z, w), points in metres, PointCloud2
// with float32 x/y/z fields, little-endian, unorganised (height 1).

#include <Eigen/Geometry>
#include <span>
#include <string>

#include "aploop/fleet/messages.hpp"

namespace aploop::fleet {

msg::Pose to_ros_pose(const Eigen::Isometry3d& T);
Eigen::Isometry3d from_ros_pose(const msg::Pose& pose);
msg::Transform to_ros_transform(const Eigen::Isometry3d& T);

/// An xyz float32 cloud (the layout RViz and Foxglove show without setup).
msg::PointCloud2 to_point_cloud2(std::span<const Eigen::Vector3d> points,
                                 const msg::Header& header);

/// "" when every number of the pose is finite and the quaternion is unit as
/// tf2 requires (|norm² - 1| <= 0.01); else what is wrong ("orientation is not a unit quaternion
/// (norm 0.2)"). Received poses are checked before they are used.
std::string pose_problem(const msg::Pose& pose);

}  // namespace aploop::fleet
