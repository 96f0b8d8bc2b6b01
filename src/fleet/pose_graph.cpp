#include "aploop/fleet/pose_graph.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Geometry>
#include <cmath>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::fleet {

std::string PoseGraphOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.positive("loss_scale", loss_scale)
      .at_least("max_iterations", max_iterations, 1)
      .at_least("max_pairs_per_edge", max_pairs_per_edge, 3);
  return v.message();
}

namespace {

// Parameters of a node: quaternion (w, x, y, z; Ceres order), translation,
// log of the scale (keeps the scale positive without bounds).
struct NodeParams {
  double q[4];
  double t[3];
  double log_s[1];
};

// (T_a^-1 T_b b - a) / sigma for one pair.
struct PairResidual {
  Eigen::Vector3d a, b;
  double inv_sigma;
  template <class T>
  bool operator()(const T* qa, const T* ta, const T* lsa, const T* qb, const T* tb, const T* lsb,
                  T* r) const {
    const T pb[3] = {T(b.x()), T(b.y()), T(b.z())};
    T rb[3];
    ceres::UnitQuaternionRotatePoint(qb, pb, rb);
    const T sb = ceres::exp(lsb[0]);
    T common[3];
    for (int i = 0; i < 3; ++i) common[i] = sb * rb[i] + tb[i] - ta[i];
    const T qa_inv[4] = {qa[0], -qa[1], -qa[2], -qa[3]};
    T in_a[3];
    ceres::UnitQuaternionRotatePoint(qa_inv, common, in_a);
    const T inv_sa = ceres::exp(-lsa[0]);
    r[0] = (inv_sa * in_a[0] - T(a.x())) * T(inv_sigma);
    r[1] = (inv_sa * in_a[1] - T(a.y())) * T(inv_sigma);
    r[2] = (inv_sa * in_a[2] - T(a.z())) * T(inv_sigma);
    return true;
  }
};

NodeParams to_params(const Sim3& T) {
  NodeParams p{};
  const Eigen::Quaterniond q(T.R);
  p.q[0] = q.w();
  p.q[1] = q.x();
  p.q[2] = q.y();
  p.q[3] = q.z();
  for (int i = 0; i < 3; ++i) p.t[i] = T.t[i];
  p.log_s[0] = std::log(T.scale);
  return p;
}

Sim3 from_params(const NodeParams& p) {
  Sim3 T;
  T.R = Eigen::Quaterniond(p.q[0], p.q[1], p.q[2], p.q[3]).normalized().toRotationMatrix();
  T.t = Eigen::Vector3d(p.t[0], p.t[1], p.t[2]);
  T.scale = std::exp(p.log_s[0]);
  return T;
}

}  // namespace

std::size_t PoseGraph::add_node(const Sim3& T_common_node, bool fixed) {
  require(T_common_node.finite(), "pose graph: node transform is not finite");
  nodes_.push_back({T_common_node, fixed});
  return nodes_.size() - 1;
}

namespace {

PoseGraphEdge checked_edge(PoseGraphEdge edge, std::size_t nodes, const PoseGraphOptions& options) {
  require_valid(options.validate());
  APLOOP_CHECK(edge.a < nodes && edge.b < nodes && edge.a != edge.b);
  const auto keep = static_cast<std::size_t>(options.max_pairs_per_edge);
  if (edge.pairs.size() > keep) {
    // Evenly spaced, so the kept pairs cover the matched region as before.
    std::vector<PointPair> kept;
    kept.reserve(keep);
    for (std::size_t k = 0; k < keep; ++k) kept.push_back(edge.pairs[k * edge.pairs.size() / keep]);
    edge.pairs = std::move(kept);
  }
  return edge;
}

}  // namespace

void PoseGraph::add_edge(PoseGraphEdge edge, const PoseGraphOptions& options) {
  edges_.push_back(checked_edge(std::move(edge), nodes_.size(), options));
}

void PoseGraph::set_edge(std::size_t i, PoseGraphEdge edge, const PoseGraphOptions& options) {
  APLOOP_CHECK(i < edges_.size());
  edges_[i] = checked_edge(std::move(edge), nodes_.size(), options);
}

PoseGraphSummary PoseGraph::optimise(const PoseGraphOptions& options) {
  require_valid(options.validate());
  PoseGraphSummary summary;
  if (edges_.empty()) {
    summary.converged = true;
    return summary;
  }
  std::vector<NodeParams> params;
  params.reserve(nodes_.size());
  for (const Node& n : nodes_) params.push_back(to_params(n.T));
  ceres::Problem problem;
  for (const PoseGraphEdge& e : edges_) {
    for (const PointPair& p : e.pairs) {
      const double sigma =
          std::sqrt(p.sigma_a * p.sigma_a + e.scale_ab * e.scale_ab * p.sigma_b * p.sigma_b);
      if (!(sigma > 0)) continue;
      auto* cost = new ceres::AutoDiffCostFunction<PairResidual, 3, 4, 3, 1, 4, 3, 1>(
          new PairResidual{p.a, p.b, 1.0 / sigma});
      NodeParams& A = params[e.a];
      NodeParams& B = params[e.b];
      problem.AddResidualBlock(cost, new ceres::CauchyLoss(options.loss_scale), A.q, A.t, A.log_s,
                               B.q, B.t, B.log_s);
      ++summary.residuals;
    }
  }
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    NodeParams& P = params[i];
    if (!problem.HasParameterBlock(P.q)) continue;
    problem.SetManifold(P.q, new ceres::QuaternionManifold);
    if (nodes_[i].fixed) {
      problem.SetParameterBlockConstant(P.q);
      problem.SetParameterBlockConstant(P.t);
      problem.SetParameterBlockConstant(P.log_s);
    }
  }
  ceres::Solver::Options solver;
  solver.max_num_iterations = options.max_iterations;
  // The Jacobian is block sparse (a pair touches two sessions) and tall (up
  // to 40 pairs x 3 rows per constraint, a few hundred constraints), while
  // the unknowns are 7 per session: the normal equations are tiny. DENSE_QR
  // factorised the whole dense Jacobian each iteration (measured: most of
  // the merger's time with 8 robots, bench/fleet_merge_scaling).
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary s;
  ceres::Solve(solver, &problem, &s);
  summary.converged = s.termination_type == ceres::CONVERGENCE;
  summary.iterations = static_cast<int>(s.iterations.size());
  summary.initial_cost = s.initial_cost;
  summary.final_cost = s.final_cost;
  if (s.IsSolutionUsable())
    for (std::size_t i = 0; i < nodes_.size(); ++i)
      if (!nodes_[i].fixed) nodes_[i].T = from_params(params[i]);
  return summary;
}

}  // namespace aploop::fleet
