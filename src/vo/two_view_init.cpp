#include "aploop/vo/two_view_init.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <opengv/relative_pose/CentralRelativeAdapter.hpp>
#include <opengv/relative_pose/methods.hpp>
#include <opengv/sac/Ransac.hpp>
#include <opengv/sac_problems/relative_pose/CentralRelativePoseSacProblem.hpp>
#include <opengv/triangulation/methods.hpp>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::vo {

std::string TwoViewOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.positive("ransac_threshold_deg", ransac_threshold_deg)
      .positive("ransac_iterations", ransac_iterations)
      .at_least("min_inliers", min_inliers, 8)
      .check(min_inlier_ratio > 0 && min_inlier_ratio <= 1, "min_inlier_ratio", min_inlier_ratio,
             "in (0, 1]")
      .non_negative("min_parallax_deg", min_parallax_deg);
  return v.message();
}

TwoViewResult solve_two_view(const std::vector<Eigen::Vector3d>& first,
                             const std::vector<Eigen::Vector3d>& second,
                             const TwoViewOptions& options) {
  require_valid(options.validate());
  require(first.size() == second.size(), "two-view initialisation: bearing lists differ in size");
  TwoViewResult result;
  const auto n = first.size();
  result.inlier.assign(n, 0);
  result.depth.assign(n, 0.0);
  if (static_cast<int>(n) < options.min_inliers) {
    result.failure =
        std::to_string(n) + " correspondences, need " + std::to_string(options.min_inliers);
    return result;
  }
  // OpenGV draws some of its random numbers from the C library's rand(); a
  // fixed seed keeps runs reproducible whatever ran before.
  std::srand(1);
  opengv::bearingVectors_t b1(first.begin(), first.end()), b2(second.begin(), second.end());
  opengv::relative_pose::CentralRelativeAdapter adapter(b1, b2);
  using Problem = opengv::sac_problems::relative_pose::CentralRelativePoseSacProblem;
  opengv::sac::Ransac<Problem> ransac;
  // Fixed seed: the same input gives the same initialisation.
  ransac.sac_model_ = std::make_shared<Problem>(adapter, Problem::STEWENIUS, false);
  const double theta = options.ransac_threshold_deg * std::numbers::pi / 180.0;
  ransac.threshold_ = 1.0 - std::cos(theta);
  ransac.max_iterations_ = options.ransac_iterations;
  if (!ransac.computeModel() || ransac.inliers_.size() < 8) {
    result.failure = "RANSAC found no relative pose";
    return result;
  }
  adapter.setR12(ransac.model_coefficients_.leftCols<3>());
  adapter.sett12(ransac.model_coefficients_.col(3));
  const opengv::transformation_t refined =
      opengv::relative_pose::optimize_nonlinear(adapter, ransac.inliers_);
  Eigen::Matrix3d r12 = refined.leftCols<3>();
  Eigen::Vector3d t12 = refined.col(3);
  if (!r12.allFinite() || !t12.allFinite() || t12.norm() < 1e-12) {
    result.failure = "degenerate relative pose";
    return result;
  }
  t12.normalize();
  adapter.setR12(r12);
  adapter.sett12(t12);
  result.T_first_second.linear() = r12;
  result.T_first_second.translation() = t12;

  // Inliers: small angular error for the refined model and a point in front
  // of both cameras.
  std::vector<double> parallax;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = opengv::triangulation::triangulate2(adapter, i);
    const Eigen::Vector3d p2 = r12.transpose() * (p - t12);
    if (!p.allFinite() || p.dot(first[i]) <= 0 || p2.dot(second[i]) <= 0) continue;
    const double e1 = std::acos(std::clamp(p.normalized().dot(first[i]), -1.0, 1.0));
    const double e2 = std::acos(std::clamp(p2.normalized().dot(second[i]), -1.0, 1.0));
    if (std::max(e1, e2) > theta) continue;
    result.inlier[i] = 1;
    result.depth[i] = p.norm();
    ++result.inliers;
    const double rotated = std::clamp(first[i].dot(r12 * second[i]), -1.0, 1.0);
    parallax.push_back(std::acos(rotated) * 180.0 / std::numbers::pi);
  }
  if (result.inliers < options.min_inliers ||
      result.inliers < options.min_inlier_ratio * static_cast<double>(n)) {
    result.failure = std::to_string(result.inliers) + " of " + std::to_string(n) + " inliers";
    return result;
  }
  std::nth_element(parallax.begin(), parallax.begin() + parallax.size() / 2, parallax.end());
  result.median_parallax_deg = parallax[parallax.size() / 2];
  if (result.median_parallax_deg < options.min_parallax_deg) {
    result.failure = "median parallax " + std::to_string(result.median_parallax_deg) +
                     " deg below " + std::to_string(options.min_parallax_deg);
    return result;
  }
  result.ok = true;
  return result;
}

}  // namespace aploop::vo
