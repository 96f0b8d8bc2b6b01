#include "aploop/eval/alignment.hpp"

#include <Eigen/SVD>
#include <cmath>

#include "aploop/core/error.hpp"

namespace aploop::eval {

Alignment parse_alignment(const std::string& name) {
  if (name == "se3") return Alignment::se3;
  if (name == "sim3") return Alignment::sim3;
  if (name == "posyaw") return Alignment::posyaw;
  if (name == "none") return Alignment::none;
  throw Error("unknown alignment '" + name + "' (choose se3, sim3, posyaw or none)");
}

std::string to_string(Alignment a) {
  switch (a) {
    case Alignment::se3:
      return "se3";
    case Alignment::sim3:
      return "sim3";
    case Alignment::posyaw:
      return "posyaw";
    case Alignment::none:
      return "none";
  }
  return "?";
}

Eigen::Isometry3d Similarity::apply(const Eigen::Isometry3d& T) const {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = rotation * T.linear();
  out.translation() = apply(Eigen::Vector3d(T.translation()));
  return out;
}

Similarity align(const Points& src, const Points& dst, Alignment alignment) {
  require(src.size() == dst.size(), "align: point sets differ in size");
  Similarity s;
  if (alignment == Alignment::none) return s;
  const std::size_t min_points = alignment == Alignment::posyaw ? 2 : 3;
  require(src.size() >= min_points, "align: needs at least " + std::to_string(min_points) +
                                        " matched poses, got " + std::to_string(src.size()));
  const double n = static_cast<double>(src.size());
  Eigen::Vector3d mu_s = Eigen::Vector3d::Zero(), mu_d = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < src.size(); ++i) {
    mu_s += src[i];
    mu_d += dst[i];
  }
  mu_s /= n;
  mu_d /= n;
  if (alignment == Alignment::posyaw) {
    // Rotation about z only: maximise sum of (R a_xy) . b_xy, closed form.
    double sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < src.size(); ++i) {
      const Eigen::Vector3d a = src[i] - mu_s, b = dst[i] - mu_d;
      sxx += a.x() * b.x() + a.y() * b.y();
      sxy += a.x() * b.y() - a.y() * b.x();
    }
    const double yaw = (sxx == 0 && sxy == 0) ? 0.0 : std::atan2(sxy, sxx);
    s.rotation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    s.translation = mu_d - s.rotation * mu_s;
    return s;
  }
  // Umeyama 1991, eqs. 38-42.
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();
  double var_s = 0;
  for (std::size_t i = 0; i < src.size(); ++i) {
    const Eigen::Vector3d a = src[i] - mu_s, b = dst[i] - mu_d;
    sigma += b * a.transpose();
    var_s += a.squaredNorm();
  }
  sigma /= n;
  var_s /= n;
  if (var_s <= 1e-18) {
    // A hovering estimate: rotation and scale are unobservable. SE(3) keeps
    // the identity rotation and matches the means; Sim(3) cannot proceed.
    require(alignment != Alignment::sim3,
            "sim3 alignment: the estimate's matched positions are all the same point, so no "
            "scale can be fitted (align with se3 or none)");
    s.translation = mu_d - mu_s;
    return s;
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(2, 2) = -1;
  s.rotation = svd.matrixU() * S * svd.matrixV().transpose();
  if (alignment == Alignment::sim3) {
    s.scale = (svd.singularValues().asDiagonal() * S).trace() / var_s;
  }
  s.translation = mu_d - s.scale * s.rotation * mu_s;
  return s;
}

}  // namespace aploop::eval
