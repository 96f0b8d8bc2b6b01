#include "aploop/fleet/ros2_convert.hpp"

#include <bit>
#include <cmath>
#include <cstring>

#include "aploop/core/text.hpp"

namespace aploop::fleet {

// PointCloud2 data is written little-endian by copying floats.
static_assert(std::endian::native == std::endian::little);

msg::Pose to_ros_pose(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  const Eigen::Vector3d p = T.translation();
  return {{p.x(), p.y(), p.z()}, {q.x(), q.y(), q.z(), q.w()}};
}

Eigen::Isometry3d from_ros_pose(const msg::Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const auto& o = pose.orientation;
  T.linear() = Eigen::Quaterniond(o.w, o.x, o.y, o.z).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return T;
}

msg::Transform to_ros_transform(const Eigen::Isometry3d& T) {
  const msg::Pose p = to_ros_pose(T);
  return {{p.position.x, p.position.y, p.position.z}, p.orientation};
}

msg::PointCloud2 to_point_cloud2(std::span<const Eigen::Vector3d> points,
                                 const msg::Header& header) {
  msg::PointCloud2 c;
  c.header = header;
  c.height = 1;
  c.width = static_cast<std::uint32_t>(points.size());
  c.fields = {{"x", 0, msg::PointField::FLOAT32, 1},
              {"y", 4, msg::PointField::FLOAT32, 1},
              {"z", 8, msg::PointField::FLOAT32, 1}};
  c.is_bigendian = false;
  c.point_step = 12;
  c.row_step = c.point_step * c.width;
  c.data.resize(static_cast<std::size_t>(c.row_step));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const float xyz[3] = {static_cast<float>(points[i].x()), static_cast<float>(points[i].y()),
                          static_cast<float>(points[i].z())};
    std::memcpy(c.data.data() + 12 * i, xyz, 12);
  }
  c.is_dense = true;
  return c;
}

std::string pose_problem(const msg::Pose& pose) {
  const auto& p = pose.position;
  const auto& o = pose.orientation;
  for (const double v : {p.x, p.y, p.z}) {
    if (!std::isfinite(v)) return "position is not finite";
  }
  for (const double v : {o.x, o.y, o.z, o.w}) {
    if (!std::isfinite(v)) return "orientation is not finite";
  }
  // tf2's rule (TF_DENORMALIZED_QUATERNION): |norm^2 - 1| at most 0.01.
  const double norm2 = o.x * o.x + o.y * o.y + o.z * o.z + o.w * o.w;
  const double norm = std::sqrt(norm2);
  if (std::abs(norm2 - 1.0) > 0.01) {
    return "orientation is not a unit quaternion (norm " + format_number(norm) + ")";
  }
  return "";
}

}  // namespace aploop::fleet
