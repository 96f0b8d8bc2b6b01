#include "aploop/vo/motion_depth.hpp"

#include <ceres/ceres.h>

#include <cmath>
#include <memory>

#include "aploop/core/lie.hpp"
#include "aploop/core/validate.hpp"
#include "reprojection_cost.hpp"

namespace aploop::vo {

std::string MotionDepthOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.positive("sigma_px", sigma_px)
      .positive("huber_sigmas", huber_sigmas)
      .positive("max_iterations", max_iterations)
      .at_least("min_features", min_features, 3)
      .positive("outlier_px", outlier_px);
  return v.message();
}

namespace {

struct Block {
  std::unique_ptr<ceres::CostFunction> cost;
  bool current = false;
};

// Square-root weight of the Huber loss at squared residual s (IRLS form).
double huber_weight(double s, double delta) {
  const double r = std::sqrt(s);
  return r <= delta ? 1.0 : std::sqrt(delta / r);
}

// All window observations of one feature as one residual block (2 rows per
// observation; parameters w, dt, rho). One block per feature rather than per
// observation cuts Ceres' per-block bookkeeping, which dominated the solve,
// and the robust loss then judges a track as a whole. Fixed-frame rows have
// zero derivatives with respect to the motion.
class FeatureCost : public ceres::CostFunction {
 public:
  explicit FeatureCost(const std::vector<Block>& parts) : parts_(&parts) {
    set_num_residuals(2 * static_cast<int>(parts.size()));
    mutable_parameter_block_sizes()->assign({3, 3, 1});
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* fixed_params[1] = {parameters[2]};
    for (std::size_t k = 0; k < parts_->size(); ++k) {
      const Block& b = (*parts_)[k];
      double* r = residuals + 2 * k;
      if (b.current) {
        double jw[6], jt[6], jr[2];
        double* jac[3] = {jw, jt, jr};
        b.cost->Evaluate(parameters, r, jacobians ? jac : nullptr);
        if (jacobians) copy_rows(jacobians, k, jw, jt, jr);
      } else {
        double jr[2];
        double* jac[1] = {jr};
        b.cost->Evaluate(fixed_params, r, jacobians ? jac : nullptr);
        if (jacobians) {
          const double zero[6] = {0, 0, 0, 0, 0, 0};
          copy_rows(jacobians, k, zero, zero, jr);
        }
      }
    }
    return true;
  }

 private:
  static void copy_rows(double** jacobians, std::size_t k, const double* jw, const double* jt,
                        const double* jr) {
    for (int row = 0; row < 2; ++row) {
      const std::size_t out = 2 * k + static_cast<std::size_t>(row);
      for (int c = 0; c < 3; ++c) {
        if (jacobians[0]) jacobians[0][out * 3 + c] = jw[row * 3 + c];
        if (jacobians[1]) jacobians[1][out * 3 + c] = jt[row * 3 + c];
      }
      if (jacobians[2]) jacobians[2][out] = jr[row];
    }
  }
  const std::vector<Block>* parts_;
};

}  // namespace

MotionDepthResult solve_motion_depth(const camera::CameraModel& camera,
                                     const Eigen::Isometry3d& T_world_predicted,
                                     const std::vector<WindowFeature>& features,
                                     const MotionDepthOptions& options) {
  require_valid(options.validate());
  MotionDepthResult result;
  const auto n = features.size();
  result.inverse_depth.resize(n);
  result.inverse_depth_variance.assign(n, 1e6);
  result.inlier.assign(n, 0);
  result.current_error_px.assign(n, 1e9);
  result.T_world_cam = T_world_predicted;

  // Per-feature residual blocks; built once and used for the solve and the covariance.
  std::vector<std::vector<Block>> blocks(n);
  std::vector<double> rho(n);
  std::vector<int> current_index(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& f = features[i];
    rho[i] = std::max(f.inverse_depth, 1e-6);
    result.inverse_depth[i] = rho[i];
    for (const auto& obs : f.observations) {
      Block b;
      b.current = obs.T_world_cam == nullptr;
      if (b.current) {
        current_index[i] = static_cast<int>(blocks[i].size());
        b.cost = std::make_unique<CurrentFrameCost>(camera, f.T_world_anchor, f.anchor_bearing,
                                                    T_world_predicted, obs.pixel, options.sigma_px);
      } else {
        b.cost = std::make_unique<FixedFrameCost>(camera, f.T_world_anchor, f.anchor_bearing,
                                                  *obs.T_world_cam, obs.pixel, options.sigma_px);
      }
      blocks[i].push_back(std::move(b));
    }
  }

  double w[3] = {0, 0, 0};
  double dt[3] = {0, 0, 0};
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.enable_fast_removal = false;
  ceres::Problem problem(problem_options);
  ceres::HuberLoss loss(options.huber_sigmas);
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  int used = 0;
  double initial_ss = 0;
  int initial_count = 0;
  std::vector<std::unique_ptr<FeatureCost>> feature_costs(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (current_index[i] < 0) continue;
    ++used;
    feature_costs[i] = std::make_unique<FeatureCost>(blocks[i]);
    problem.AddResidualBlock(feature_costs[i].get(), &loss, w, dt, &rho[i]);
    {
      double r[2];
      const double* params[3] = {w, dt, &rho[i]};
      blocks[i][current_index[i]].cost->Evaluate(params, r, nullptr);
      initial_ss += r[0] * r[0] + r[1] * r[1];
      ++initial_count;
    }
    problem.SetParameterLowerBound(&rho[i], 0, 1e-9);
    if (!options.optimise_depths) {
      problem.SetParameterBlockConstant(&rho[i]);
    } else {
      ordering->AddElementToGroup(&rho[i], 0);
    }
  }
  result.used_features = used;
  result.initial_rms_px =
      initial_count ? options.sigma_px * std::sqrt(initial_ss / (2.0 * initial_count)) : 0.0;
  if (used < options.min_features) {
    result.failure = "only " + std::to_string(used) + " features with >= 3 observations (need " +
                     std::to_string(options.min_features) + ")";
    return result;
  }
  ordering->AddElementToGroup(w, 1);
  ordering->AddElementToGroup(dt, 1);

  ceres::Solver::Options solver;
  solver.linear_solver_type = options.optimise_depths ? ceres::DENSE_SCHUR : ceres::DENSE_QR;
  if (options.optimise_depths) solver.linear_solver_ordering = ordering;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = 1;
  solver.minimizer_progress_to_stdout = false;
  solver.logging_type = ceres::SILENT;
  solver.function_tolerance = 1e-6;
  solver.parameter_tolerance = 1e-8;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  result.iterations = static_cast<int>(summary.iterations.size());
  if (!summary.IsSolutionUsable()) {
    result.failure = "least squares failed: " + summary.message;
    return result;
  }
  const Eigen::Vector3d w_sol(w[0], w[1], w[2]);
  const Eigen::Vector3d dt_sol(dt[0], dt[1], dt[2]);
  if (!w_sol.allFinite() || !dt_sol.allFinite()) {
    result.failure = "non-finite motion";
    return result;
  }
  result.T_world_cam = apply_increment(T_world_predicted, w_sol, dt_sol);

  // Gauss-Newton Hessian at the solution with the Huber weights (IRLS), then
  // the Schur complement on the pose: S = H_pp - sum_i h_i h_i^T / H_ii.
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  Mat6 hpp = Mat6::Zero();
  std::vector<Vec6> hp_rho(n, Vec6::Zero());
  std::vector<double> h_rho(n, 0.0);
  double final_ss = 0;
  int final_count = 0;
  const double* params[3] = {w, dt, nullptr};
  std::vector<double> res, jw, jt, jr;
  for (std::size_t i = 0; i < n; ++i) {
    if (current_index[i] < 0) continue;
    result.inverse_depth[i] = rho[i];
    params[2] = &rho[i];
    const auto m = static_cast<std::size_t>(feature_costs[i]->num_residuals());
    res.resize(m);
    jw.resize(3 * m);
    jt.resize(3 * m);
    jr.resize(m);
    double* jac[3] = {jw.data(), jt.data(), jr.data()};
    feature_costs[i]->Evaluate(params, res.data(), jac);
    // One Huber weight per feature, as the loss sees the block.
    double s_total = 0;
    for (double r : res) s_total += r * r;
    const double wt2 = std::pow(huber_weight(s_total, options.huber_sigmas), 2);
    double worst = 0;
    for (std::size_t k = 0; 2 * k < m; ++k) {
      const double s = res[2 * k] * res[2 * k] + res[2 * k + 1] * res[2 * k + 1];
      const Eigen::Vector2d jrho(jr[2 * k], jr[2 * k + 1]);
      h_rho[i] += wt2 * jrho.squaredNorm();
      if (static_cast<int>(k) == current_index[i]) {
        Eigen::Matrix<double, 2, 6> jp;
        jp.leftCols<3>() = Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>>(&jt[6 * k]);
        jp.rightCols<3>() = Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>>(&jw[6 * k]);
        hpp += wt2 * jp.transpose() * jp;
        hp_rho[i] += wt2 * jp.transpose() * jrho;
        result.current_error_px[i] = options.sigma_px * std::sqrt(s);
        final_ss += s;
        ++final_count;
      } else {
        worst = std::max(worst, options.sigma_px * std::sqrt(s));
      }
    }
    result.inlier[i] =
        result.current_error_px[i] < options.outlier_px && worst < 2.0 * options.outlier_px;
  }
  result.final_rms_px =
      final_count ? options.sigma_px * std::sqrt(final_ss / (2.0 * final_count)) : 0.0;
  Mat6 schur = hpp;
  for (std::size_t i = 0; i < n; ++i) {
    if (current_index[i] < 0 || !options.optimise_depths) continue;
    if (h_rho[i] > 1e-12) schur -= hp_rho[i] * hp_rho[i].transpose() / h_rho[i];
  }
  const Eigen::LDLT<Mat6> ldlt(schur);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || ldlt.vectorD().minCoeff() <= 1e-12) {
    result.failure = "motion not observable (singular Hessian)";
    return result;
  }
  result.covariance = ldlt.solve(Mat6::Identity());
  for (std::size_t i = 0; i < n; ++i) {
    if (current_index[i] < 0 || h_rho[i] <= 1e-12) continue;
    // Marginal variance: conditional 1/H_ii plus what the pose uncertainty adds.
    const Vec6 k = hp_rho[i] / h_rho[i];
    result.inverse_depth_variance[i] = 1.0 / h_rho[i] + k.dot(result.covariance * k);
  }
  result.ok = true;
  return result;
}

}  // namespace aploop::vo
