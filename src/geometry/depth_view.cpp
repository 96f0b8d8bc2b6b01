#include "aploop/geometry/depth_view.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "aploop/core/error.hpp"

namespace aploop::geometry {

std::optional<Eigen::Vector3d> DepthView::project(const Eigen::Vector3f& p) const {
  const Eigen::Vector3d h = P_ * p.cast<double>().homogeneous();
  if (!(h.z() > 1e-6)) return std::nullopt;
  return Eigen::Vector3d(h.x() / h.z(), h.y() / h.z(), h.z());
}

std::optional<DepthView> DepthView::fit(const Cloud& cloud) {
  if (!cloud.organized() || cloud.size() < 12 || cloud.width < 2 || cloud.height < 2)
    return std::nullopt;
  // DLT on up to ~3000 evenly spread points, with Hartley normalisation.
  const std::size_t n = cloud.size();
  const std::size_t step = std::max<std::size_t>(1, n / 3000);
  std::vector<std::size_t> pick;
  for (std::size_t i = 0; i < n; i += step) pick.push_back(i);
  Eigen::Vector3d mean3 = Eigen::Vector3d::Zero();
  Eigen::Vector2d mean2 = Eigen::Vector2d::Zero();
  const auto uv = [&](std::size_t i) {
    const std::uint32_t px = cloud.pixel[i];
    return Eigen::Vector2d(px % cloud.width, px / cloud.width);
  };
  for (std::size_t i : pick) mean3 += cloud.points[i].cast<double>(), mean2 += uv(i);
  mean3 /= pick.size();
  mean2 /= pick.size();
  double s3 = 0, s2 = 0;
  for (std::size_t i : pick)
    s3 += (cloud.points[i].cast<double>() - mean3).norm(), s2 += (uv(i) - mean2).norm();
  s3 = std::sqrt(3.0) * pick.size() / std::max(s3, 1e-12);
  s2 = std::sqrt(2.0) * pick.size() / std::max(s2, 1e-12);
  Eigen::MatrixXd A(2 * pick.size(), 12);
  for (std::size_t k = 0; k < pick.size(); ++k) {
    const Eigen::Vector4d X = ((cloud.points[pick[k]].cast<double>() - mean3) * s3).homogeneous();
    const Eigen::Vector2d x = (uv(pick[k]) - mean2) * s2;
    A.row(2 * k) << X.transpose(), Eigen::RowVector4d::Zero(), -x.x() * X.transpose();
    A.row(2 * k + 1) << Eigen::RowVector4d::Zero(), X.transpose(), -x.y() * X.transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd p = svd.matrixV().col(11);
  Eigen::Matrix<double, 3, 4> Pn;
  Pn << p.segment<4>(0).transpose(), p.segment<4>(4).transpose(), p.segment<4>(8).transpose();
  Eigen::Matrix3d T2 = Eigen::Matrix3d::Identity();  // pixel <- normalised
  T2(0, 0) = T2(1, 1) = 1 / s2;
  T2.block<2, 1>(0, 2) = mean2;
  Eigen::Matrix4d T3 = Eigen::Matrix4d::Identity();  // normalised <- world
  T3.block<3, 3>(0, 0) *= s3;
  T3.block<3, 1>(0, 3) = -s3 * mean3;
  DepthView v;
  v.P_ = T2 * Pn * T3;
  // Scale row 3 to unit direction: then P_ * X gives the optical depth [m].
  const double norm3 = v.P_.row(2).head<3>().norm();
  if (!(norm3 > 0)) return std::nullopt;
  v.P_ /= norm3;
  if ((v.P_ * cloud.points[0].cast<double>().homogeneous()).z() < 0) v.P_ = -v.P_;
  // P_ = [M | m]: the centre C has M C + m = 0.
  v.centre_ = -v.P_.leftCols<3>().partialPivLu().solve(v.P_.col(3));
  v.width_ = cloud.width;
  v.height_ = cloud.height;
  v.depth_.assign(std::size_t(cloud.width) * cloud.height, std::numeric_limits<float>::quiet_NaN());
  v.label_.assign(v.depth_.size(), 0);
  double sq = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto q = v.project(cloud.points[i]);
    if (!q) return std::nullopt;
    sq += (q->head<2>() - uv(i)).squaredNorm();
    v.depth_[cloud.pixel[i]] = static_cast<float>(q->z());
    if (cloud.labelled()) v.label_[cloud.pixel[i]] = cloud.labels[i];
  }
  v.rms_ = std::sqrt(sq / n);
  if (!(v.rms_ < 1.0)) return std::nullopt;
  return v;
}

void DepthView::set_labels(const Cloud& cloud, const std::vector<std::uint32_t>& labels) {
  APLOOP_CHECK(labels.size() == cloud.size() && cloud.organized());
  for (std::size_t i = 0; i < cloud.size(); ++i) label_[cloud.pixel[i]] = labels[i];
}

std::optional<Measured> DepthView::measure(const Eigen::Vector3f& p) const {
  const auto q = project(p);
  if (!q) return std::nullopt;
  const long u = std::lround(q->x()), v = std::lround(q->y());
  if (u < 0 || v < 0 || u >= width_ || v >= height_) return std::nullopt;
  const std::size_t px = std::size_t(v) * width_ + u;
  const float d = depth_[px];
  if (std::isnan(d)) return std::nullopt;
  // Depth is linear along a ray from the centre: the point at depth d on
  // the ray through p is C + (p - C) d / z.
  const Eigen::Vector3d c = centre_ + (p.cast<double>() - centre_) * (d / q->z());
  return Measured{q->z(), d, label_[px], c.cast<float>()};
}

Probe DepthView::probe(const Eigen::Vector3f& p, float margin) const {
  const auto q = project(p);
  if (!q) return {};
  const long u = std::lround(q->x()), v = std::lround(q->y());
  if (u < 0 || v < 0 || u >= width_ || v >= height_) return {};
  const std::size_t px = std::size_t(v) * width_ + u;
  const float d = depth_[px];
  if (std::isnan(d)) return {};
  const double z = q->z();
  if (z < d - margin) return {Seen::kFree, 0, 0};
  if (z <= d + margin) return {Seen::kSurface, label_[px], 0};
  return {Seen::kHidden, label_[px], static_cast<float>(z - d)};
}

}  // namespace aploop::geometry
