#pragma once
// Private to the vo module (Ceres). Marginalisation of states out of a
// nonlinear least-squares problem into a linear prior on the states they
// were connected to (issue 14), as the sliding windows of OKVIS (Leutenegger
// et al., IJRR 2015) and VINS-Mono (Qin et al., T-RO 2018) do:
//  1. the residual blocks that touch a state to remove are linearised at the
//     current estimate x0: r(x0 [+] dx) ~ r0 + J dx (tangent Jacobians; a
//     robust loss scales both by sqrt(rho'), the first-order correction);
//  2. their Gauss-Newton system H dx = -b (H = J^T J, b = J^T r0) is split
//     into removed (m) and kept (k) parameters and the Schur complement
//        H* = H_kk - H_km H_mm^-1 H_mk,   b* = b_k - H_km H_mm^-1 b_m
//     is the information the removed residuals carried about the kept states;
//  3. H* = V S V^T is factored (eigenvalues below a relative threshold are
//     dropped: directions the removed residuals did not constrain) into the
//     linear residual  e(x) = S^1/2 V^T dx + S^-1/2 V^T b*,  dx = x [-] x0,
//     whose squared norm is, up to a constant, the removed part of the cost.
// Consistency: the prior's Jacobian stays the one evaluated at x0 (it is
// never re-linearised), i.e. first-estimate Jacobians for the prior; the
// residual value moves with x through dx only. The kept states' other
// residuals are linearised wherever the solver is, as in VINS-Mono; the
// window pins the four unobservable directions (position, yaw) with an
// explicit prior on its first keyframe, which the marginalisation carries
// on, so the inconsistency this allows cannot build up along the gauge.

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace aploop::vo {

/// How a parameter block is perturbed.
enum class BlockKind {
  euclidean,   ///< x + dx
  quaternion,  ///< Eigen x, y, z, w order, q Exp(dx) (RightQuaternionManifold)
};

struct ParameterBlock {
  double* data = nullptr;
  int size = 0;  ///< ambient
  BlockKind kind = BlockKind::euclidean;
  [[nodiscard]] int tangent_size() const { return kind == BlockKind::quaternion ? 3 : size; }
};

/// One residual block as the problem holds it (cost and loss are borrowed:
/// they must outlive marginalise()).
struct ResidualTerm {
  const ceres::CostFunction* cost = nullptr;
  const ceres::LossFunction* loss = nullptr;  ///< may be null
  std::vector<ParameterBlock> blocks;         ///< in the cost's parameter order
};

/// The linear prior left by a marginalisation: e = J (x [-] x0) + e0.
struct LinearPrior {
  std::vector<ParameterBlock> blocks;   ///< the kept blocks it constrains
  std::vector<std::vector<double>> x0;  ///< their linearisation points (ambient)
  Eigen::MatrixXd J;                    ///< rank x sum of tangent sizes
  Eigen::VectorXd e0;                   ///< rank
  [[nodiscard]] int tangent_dim() const { return static_cast<int>(J.cols()); }
  /// H* = J^T J (the kept states' information from the removed residuals).
  [[nodiscard]] Eigen::MatrixXd information() const { return J.transpose() * J; }
};

/// The Gauss-Newton system of some residuals with some blocks eliminated:
/// H* dx = -b* over `kept` (tangent, in that order).
struct ReducedSystem {
  std::vector<ParameterBlock> kept;
  Eigen::MatrixXd H;
  Eigen::VectorXd b;
};

/// Linearises `terms` at the current values of their blocks and eliminates
/// the blocks in `remove` by the Schur complement (H_mm by a pseudo-inverse,
/// eigenvalues below relative_eps of its largest diagonal entry dropped).
/// Removed scalars that share no term with another removed scalar (inverse
/// depths) are eliminated first, one by one; the other removed blocks by one
/// dense pseudo-inverse (the same Schur complement, at a fraction of the
/// cost when there are hundreds of depths). The kept blocks
/// come in `kept_order` first (those the terms touch), then any others in
/// first-seen order.
ReducedSystem reduce(const std::vector<ResidualTerm>& terms, const std::vector<double*>& remove,
                     double relative_eps = 1e-10, const std::vector<double*>& kept_order = {});

/// Linearises `terms` at the current values of their blocks and
/// marginalises the blocks whose data pointers are in `remove`; every other
/// block the terms touch is kept. Returns an empty prior (no blocks) when
/// nothing is kept. `relative_eps` drops eigenvalues of H* below
/// relative_eps * its largest.
LinearPrior marginalise(const std::vector<ResidualTerm>& terms, const std::vector<double*>& remove,
                        double relative_eps = 1e-10);

/// The prior as a Ceres cost over its kept blocks (ambient Jacobians for the
/// quaternion blocks, consistent with RightQuaternionManifold).
class LinearPriorCost : public ceres::CostFunction {
 public:
  explicit LinearPriorCost(LinearPrior prior);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;
  [[nodiscard]] const LinearPrior& prior() const { return prior_; }

 private:
  LinearPrior prior_;
};

/// dx = x [-] x0 of one block (tangent).
Eigen::VectorXd block_minus(const ParameterBlock& block, const double* x, const double* x0);

}  // namespace aploop::vo
