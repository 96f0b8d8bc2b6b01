#include "first_estimate_cost.hpp"

#include <Eigen/Core>

#include "aploop/core/error.hpp"
#include "imu_factor.hpp"

namespace aploop::vo {

FirstEstimateCost::FirstEstimateCost(const ceres::CostFunction* inner, std::vector<BlockKind> kinds,
                                     std::vector<const double*> first)
    : inner_(inner), kinds_(std::move(kinds)), first_(std::move(first)) {
  APLOOP_CHECK(
      kinds_.size() == inner_->parameter_block_sizes().size() && first_.size() == kinds_.size(),
      "FirstEstimateCost: one kind and one first estimate per parameter block");
  *mutable_parameter_block_sizes() = inner_->parameter_block_sizes();
  set_num_residuals(inner_->num_residuals());
}

bool FirstEstimateCost::Evaluate(double const* const* parameters, double* residuals,
                                 double** jacobians) const {
  if (!inner_->Evaluate(parameters, residuals, nullptr)) return false;
  if (jacobians == nullptr) return true;
  const std::size_t n = kinds_.size();
  std::vector<const double*> at(n);
  for (std::size_t k = 0; k < n; ++k) at[k] = first_[k] != nullptr ? first_[k] : parameters[k];
  const int rows = num_residuals();
  std::vector<double> scratch(static_cast<std::size_t>(rows));
  if (!inner_->Evaluate(at.data(), scratch.data(), jacobians)) return false;
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  for (std::size_t k = 0; k < n; ++k) {
    if (jacobians[k] == nullptr || first_[k] == nullptr || kinds_[k] != BlockKind::quaternion) {
      continue;
    }
    // Ambient at the first estimate -> tangent there -> ambient at the
    // current value, so that Ceres's product with the current Plus Jacobian
    // gives the first estimate's tangent Jacobian.
    Eigen::Map<RowMatrix> J(jacobians[k], rows, 4);
    const RowMatrix tangent = J * RightQuaternionManifold::plus_jacobian(first_[k]);
    J = tangent * 4.0 * RightQuaternionManifold::plus_jacobian(parameters[k]).transpose();
  }
  return true;
}

}  // namespace aploop::vo
