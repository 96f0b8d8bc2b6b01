#include "aploop/fleet/message_checks.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "aploop/core/text.hpp"
#include "aploop/fleet/ros2_convert.hpp"

namespace aploop::fleet {
namespace {

bool finite(const msg::Vector3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// An N×N row-major covariance: finite, symmetric (relative 1e-6) and positive
// semi-definite (smallest eigenvalue >= -1e-9 of the largest magnitude).
template <std::size_t N>
std::string covariance_problem(const std::array<double, N * N>& c, const std::string& name,
                               bool may_be_absent) {
  if (may_be_absent && c[0] == -1.0) return "";
  for (const double v : c) {
    if (!std::isfinite(v)) return name + " is not finite";
  }
  const Eigen::Map<const Eigen::Matrix<double, N, N, Eigen::RowMajor>> m(c.data());
  const double scale = std::max(m.cwiseAbs().maxCoeff(), 1e-300);
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-6 * scale) return name + " is not symmetric";
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(m, Eigen::EigenvaluesOnly);
  const double smallest = eig.eigenvalues().minCoeff();
  if (smallest < -1e-9 * scale) {
    return name + " is not positive semi-definite (eigenvalue " + format_number(smallest) + ")";
  }
  return "";
}

std::string prefixed(const std::string& prefix, const std::string& problem) {
  return problem.empty() ? "" : prefix + problem;
}

std::string check(const msg::Pose& p) { return prefixed("pose: ", pose_problem(p)); }
std::string check(const msg::Transform& t) {
  return prefixed("transform: ",
                  pose_problem({{t.translation.x, t.translation.y, t.translation.z}, t.rotation}));
}

}  // namespace

// Any value of these is a value (a point may be anywhere, a stamp any time).
std::string message_problem(const msg::Time&) { return ""; }
std::string message_problem(const msg::Header&) { return ""; }
std::string message_problem(const msg::Point&) { return ""; }
std::string message_problem(const msg::PointField&) { return ""; }
std::string message_problem(const msg::Vector3& m) {
  return finite(m) ? "" : "vector is not finite";
}

std::string message_problem(const msg::Pose& m) { return check(m); }
std::string message_problem(const msg::PoseStamped& m) { return check(m.pose); }
std::string message_problem(const msg::Quaternion& q) {
  return prefixed("quaternion: ", pose_problem({{}, q}));
}
std::string message_problem(const msg::Transform& m) { return check(m); }
std::string message_problem(const msg::TransformStamped& m) { return check(m.transform); }
std::string message_problem(const msg::TFMessage& m) {
  for (std::size_t i = 0; i < m.transforms.size(); ++i) {
    if (std::string p = check(m.transforms[i].transform); !p.empty()) {
      return "transforms[" + std::to_string(i) + "] " + p;
    }
  }
  return "";
}
std::string message_problem(const msg::PoseWithCovariance& m) {
  if (std::string p = check(m.pose); !p.empty()) return p;
  return covariance_problem<6>(m.covariance, "pose covariance", false);
}
std::string message_problem(const msg::Twist& m) {
  return finite(m.linear) && finite(m.angular) ? "" : "twist is not finite";
}
std::string message_problem(const msg::TwistWithCovariance& m) {
  if (std::string p = message_problem(m.twist); !p.empty()) return p;
  return covariance_problem<6>(m.covariance, "twist covariance", false);
}
std::string message_problem(const msg::Odometry& m) {
  if (std::string p = message_problem(m.pose); !p.empty()) return p;
  return message_problem(m.twist);
}
std::string message_problem(const msg::Imu& m) {
  // Orientation is optional: covariance[0] = -1 says it is not provided.
  if (m.orientation_covariance[0] != -1.0) {
    if (std::string p = pose_problem({{}, m.orientation}); !p.empty()) return p;
  }
  if (!finite(m.angular_velocity)) return "angular_velocity is not finite";
  if (!finite(m.linear_acceleration)) return "linear_acceleration is not finite";
  for (const auto& [c, name] :
       {std::pair{&m.orientation_covariance, "orientation_covariance"},
        {&m.angular_velocity_covariance, "angular_velocity_covariance"},
        {&m.linear_acceleration_covariance, "linear_acceleration_covariance"}}) {
    if (std::string p = covariance_problem<3>(*c, name, true); !p.empty()) return p;
  }
  return "";
}
std::string message_problem(const msg::Image& m) {
  const std::uint64_t need = std::uint64_t{m.step} * m.height;
  if (m.data.size() != need) {
    return "image data has " + std::to_string(m.data.size()) +
           " bytes, step x height = " + std::to_string(need);
  }
  if (m.height > 0 && m.step < m.width)
    return "image step " + std::to_string(m.step) + " is shorter than its width";
  return "";
}
std::string message_problem(const msg::PointCloud2& m) {
  const std::uint64_t need = std::uint64_t{m.row_step} * m.height;
  if (m.data.size() != need) {
    return "cloud data has " + std::to_string(m.data.size()) +
           " bytes, row_step x height = " + std::to_string(need);
  }
  if (std::uint64_t{m.point_step} * m.width > m.row_step)
    return "cloud row_step is shorter than point_step x width";
  static constexpr std::uint32_t kSize[] = {0, 1, 1, 2, 2, 4, 4, 4, 8};
  for (const auto& f : m.fields) {
    if (f.datatype < 1 || f.datatype > 8)
      return "field " + f.name + " has datatype " + std::to_string(f.datatype);
    if (std::uint64_t{f.offset} +
            std::uint64_t{kSize[f.datatype]} * std::max<std::uint32_t>(f.count, 1) >
        m.point_step) {
      return "field " + f.name + " lies outside point_step";
    }
  }
  return "";
}

}  // namespace aploop::fleet
