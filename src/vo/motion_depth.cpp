#include "aploop/vo/motion_depth.hpp"

#include <ceres/ceres.h>

#include <cmath>
#include <memory>

#include "so3.hpp"

namespace aploop::vo {

std::string MotionDepthOptions::validate() const {
  if (!(sigma_px > 0) || !std::isfinite(sigma_px)) return "sigma_px must be positive";
  if (!(huber_sigmas > 0)) return "huber_sigmas must be positive";
  if (max_iterations < 1) return "max_iterations must be at least 1";
  if (min_features < 3) return "min_features must be at least 3";
  if (!(outlier_px > 0)) return "outlier_px must be positive";
  return {};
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

}  // namespace

MotionDepthResult solve_motion_depth(const camera::CameraModel& camera, const CameraPose& predicted,
                                     const std::vector<WindowFeature>& features,
                                     const MotionDepthOptions& options) {
  MotionDepthResult result;
  const auto n = features.size();
  result.inverse_depth.resize(n);
  result.inverse_depth_variance.assign(n, 1e6);
  result.inlier.assign(n, 0);
  result.current_error_px.assign(n, 1e9);
  result.pose = predicted;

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
      b.current = obs.pose == nullptr;
      if (b.current) {
        current_index[i] = static_cast<int>(blocks[i].size());
        b.cost = std::make_unique<CurrentFrameCost>(camera, f.anchor, f.anchor_bearing, predicted,
                                                    obs.pixel, options.sigma_px);
      } else {
        b.cost = std::make_unique<FixedFrameCost>(camera, f.anchor, f.anchor_bearing, *obs.pose,
                                                  obs.pixel, options.sigma_px);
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
  for (std::size_t i = 0; i < n; ++i) {
    if (current_index[i] < 0) continue;
    ++used;
    for (auto& b : blocks[i]) {
      if (b.current) {
        problem.AddResidualBlock(b.cost.get(), &loss, w, dt, &rho[i]);
        double r[2];
        const double* params[3] = {w, dt, &rho[i]};
        b.cost->Evaluate(params, r, nullptr);
        initial_ss += r[0] * r[0] + r[1] * r[1];
        ++initial_count;
      } else {
        problem.AddResidualBlock(b.cost.get(), &loss, &rho[i]);
      }
    }
    problem.SetParameterLowerBound(&rho[i], 0, 1e-9);
    if (!options.optimise_depths)
      problem.SetParameterBlockConstant(&rho[i]);
    else
      ordering->AddElementToGroup(&rho[i], 0);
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
  result.pose = apply_increment(predicted, w_sol, dt_sol);

  // Gauss-Newton Hessian at the solution with the Huber weights (IRLS), then
  // the Schur complement on the pose: S = H_pp - sum_i h_i h_i^T / H_ii.
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  Mat6 hpp = Mat6::Zero();
  std::vector<Vec6> hp_rho(n, Vec6::Zero());
  std::vector<double> h_rho(n, 0.0);
  double final_ss = 0;
  int final_count = 0;
  const double* params_cur[3] = {w, dt, nullptr};
  for (std::size_t i = 0; i < n; ++i) {
    if (current_index[i] < 0) continue;
    result.inverse_depth[i] = rho[i];
    params_cur[2] = &rho[i];
    const double* params_fixed[1] = {&rho[i]};
    double worst = 0;
    for (auto& b : blocks[i]) {
      double r[2];
      if (b.current) {
        double jw[6], jt[6], jr[2];
        double* jac[3] = {jw, jt, jr};
        b.cost->Evaluate(params_cur, r, jac);
        const double s = r[0] * r[0] + r[1] * r[1];
        const double wt = huber_weight(s, options.huber_sigmas);
        Eigen::Matrix<double, 2, 6> jp;
        jp.leftCols<3>() = Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>>(jt);
        jp.rightCols<3>() = Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>>(jw);
        const Eigen::Vector2d jrho(jr[0], jr[1]);
        hpp += wt * wt * jp.transpose() * jp;
        hp_rho[i] += wt * wt * jp.transpose() * jrho;
        h_rho[i] += wt * wt * jrho.squaredNorm();
        result.current_error_px[i] = options.sigma_px * std::sqrt(s);
        final_ss += s;
        ++final_count;
      } else {
        double jr[2];
        double* jac[1] = {jr};
        b.cost->Evaluate(params_fixed, r, jac);
        const double s = r[0] * r[0] + r[1] * r[1];
        const double wt = huber_weight(s, options.huber_sigmas);
        h_rho[i] += wt * wt * (jr[0] * jr[0] + jr[1] * jr[1]);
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
