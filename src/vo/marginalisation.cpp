#include "marginalisation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>

#include "aploop/core/error.hpp"
#include "aploop/core/lie.hpp"
#include "imu_factor.hpp"

namespace aploop::vo {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Tangent Jacobian from the ambient one the cost returns.
Eigen::MatrixXd to_tangent(const ParameterBlock& b, const RowMatrix& ambient) {
  if (b.kind == BlockKind::euclidean) return ambient;
  return ambient * RightQuaternionManifold::plus_jacobian(b.data);
}

}  // namespace

Eigen::VectorXd block_minus(const ParameterBlock& block, const double* x, const double* x0) {
  if (block.kind == BlockKind::quaternion) {
    const Eigen::Map<const Eigen::Quaterniond> q(x), q0(x0);
    return so3::log(Eigen::Quaterniond(q0.conjugate() * q));
  }
  Eigen::VectorXd d(block.size);
  for (int i = 0; i < block.size; ++i) d(i) = x[i] - x0[i];
  return d;
}

ReducedSystem reduce(const std::vector<ResidualTerm>& terms, const std::vector<double*>& remove,
                     double relative_eps, const std::vector<double*>& kept_order) {
  // Columns: removed blocks first, then kept ones (kept_order first), each in
  // first-seen order.
  std::vector<ParameterBlock> removed, kept;
  std::map<const double*, int> column;
  auto is_removed = [&](const double* p) {
    return std::find(remove.begin(), remove.end(), p) != remove.end();
  };
  for (int pass = 0; pass < 3; ++pass) {
    for (const auto& t : terms) {
      for (const auto& b : t.blocks) {
        if (column.count(b.data) || is_removed(b.data) != (pass == 0)) continue;
        const bool ordered =
            std::find(kept_order.begin(), kept_order.end(), b.data) != kept_order.end();
        if (pass == 1 && !ordered) continue;  // the ordered ones, below
        column[b.data] = -1;
        (pass == 0 ? removed : kept).push_back(b);
      }
    }
    if (pass == 1) {
      std::stable_sort(kept.begin(), kept.end(), [&](const auto& a, const auto& b) {
        return std::find(kept_order.begin(), kept_order.end(), a.data) <
               std::find(kept_order.begin(), kept_order.end(), b.data);
      });
    }
  }
  int m = 0, n = 0;
  for (const auto& b : removed) {
    column[b.data] = m;
    m += b.tangent_size();
  }
  for (const auto& b : kept) {
    column[b.data] = m + n;
    n += b.tangent_size();
  }
  ReducedSystem out;
  out.kept = kept;
  if (kept.empty()) return out;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m + n, m + n);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(m + n);
  for (const auto& t : terms) {
    const int rows = t.cost->num_residuals();
    Eigen::VectorXd r(rows);
    std::vector<RowMatrix> ambient;
    std::vector<double*> jac_ptrs;
    std::vector<const double*> params;
    for (const auto& b : t.blocks) {
      ambient.emplace_back(rows, b.size);
      params.push_back(b.data);
    }
    for (auto& a : ambient) jac_ptrs.push_back(a.data());
    APLOOP_CHECK(t.cost->Evaluate(params.data(), r.data(), jac_ptrs.data()),
                 "marginalise: a residual failed to evaluate at the linearisation point");
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(rows, m + n);
    for (std::size_t k = 0; k < t.blocks.size(); ++k) {
      J.middleCols(column[t.blocks[k].data], t.blocks[k].tangent_size()) =
          to_tangent(t.blocks[k], ambient[k]);
    }
    if (t.loss != nullptr) {
      // First-order robust weighting (Triggs et al.'s correction without the
      // second-order term): an outlier keeps only the information its
      // down-weighted residual has in the solve.
      double rho[3];
      t.loss->Evaluate(r.squaredNorm(), rho);
      const double w = std::sqrt(std::max(rho[1], 0.0));
      r *= w;
      J *= w;
    }
    H.noalias() += J.transpose() * J;
    g.noalias() += J.transpose() * r;
  }
  Eigen::MatrixXd Hs = H.bottomRightCorner(n, n);
  Eigen::VectorXd gs = g.tail(n);
  if (m > 0) {
    // H_mm can be singular (e.g. a feature depth seen once): a
    // pseudo-inverse through its eigen decomposition.
    const Eigen::MatrixXd Hmm = 0.5 * (H.topLeftCorner(m, m) + H.topLeftCorner(m, m).transpose());
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Hmm);
    const double top = std::max(es.eigenvalues().maxCoeff(), 0.0);
    Eigen::VectorXd inv = es.eigenvalues();
    for (int i = 0; i < m; ++i) inv(i) = inv(i) > relative_eps * top && inv(i) > 0 ? 1 / inv(i) : 0;
    const Eigen::MatrixXd Hmm_inv =
        es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
    const Eigen::MatrixXd Hkm = H.bottomLeftCorner(n, m);
    Hs.noalias() -= Hkm * Hmm_inv * Hkm.transpose();
    gs.noalias() -= Hkm * (Hmm_inv * g.head(m));
  }
  out.H = 0.5 * (Hs + Hs.transpose());
  out.b = gs;
  return out;
}

LinearPrior marginalise(const std::vector<ResidualTerm>& terms, const std::vector<double*>& remove,
                        double relative_eps) {
  ReducedSystem red = reduce(terms, remove, relative_eps);
  LinearPrior prior;
  if (red.kept.empty()) return prior;
  const Eigen::MatrixXd& Hs = red.H;
  const Eigen::VectorXd& gs = red.b;
  const int n = static_cast<int>(Hs.rows());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Hs);
  const double top = std::max(es.eigenvalues().maxCoeff(), 0.0);
  std::vector<int> keep;
  for (int i = 0; i < n; ++i) {
    if (es.eigenvalues()(i) > relative_eps * top && es.eigenvalues()(i) > 0) keep.push_back(i);
  }
  const int rank = static_cast<int>(keep.size());
  prior.J.resize(rank, n);
  prior.e0.resize(rank);
  for (int k = 0; k < rank; ++k) {
    const double s = std::sqrt(es.eigenvalues()(keep[static_cast<std::size_t>(k)]));
    const Eigen::VectorXd v = es.eigenvectors().col(keep[static_cast<std::size_t>(k)]);
    prior.J.row(k) = s * v.transpose();
    prior.e0(k) = v.dot(gs) / s;
  }
  prior.blocks = red.kept;
  for (const auto& b : prior.blocks) prior.x0.emplace_back(b.data, b.data + b.size);
  return prior;
}

LinearPriorCost::LinearPriorCost(LinearPrior prior) : prior_(std::move(prior)) {
  for (const auto& b : prior_.blocks) mutable_parameter_block_sizes()->push_back(b.size);
  set_num_residuals(static_cast<int>(prior_.J.rows()));
}

bool LinearPriorCost::Evaluate(double const* const* parameters, double* residuals,
                               double** jacobians) const {
  const int rows = static_cast<int>(prior_.J.rows());
  Eigen::VectorXd dx(prior_.tangent_dim());
  int c = 0;
  for (std::size_t k = 0; k < prior_.blocks.size(); ++k) {
    const auto& b = prior_.blocks[k];
    dx.segment(c, b.tangent_size()) = block_minus(b, parameters[k], prior_.x0[k].data());
    c += b.tangent_size();
  }
  Eigen::Map<Eigen::VectorXd>(residuals, rows) = prior_.J * dx + prior_.e0;
  if (jacobians == nullptr) return true;
  c = 0;
  for (std::size_t k = 0; k < prior_.blocks.size(); ++k) {
    const auto& b = prior_.blocks[k];
    const int ts = b.tangent_size();
    if (jacobians[k] != nullptr) {
      Eigen::Map<RowMatrix> J(jacobians[k], rows, b.size);
      if (b.kind == BlockKind::euclidean) {
        J = prior_.J.middleCols(c, ts);
      } else {
        // As ImuFactor: J_t P^+ so that Ceres's product with the Plus
        // Jacobian P gives J_t back. (The Jacobian of Log(q0^-1 q) is taken
        // as the identity: first-order at the linearisation point.)
        J = prior_.J.middleCols(c, 3) * 4.0 *
            RightQuaternionManifold::plus_jacobian(parameters[k]).transpose();
      }
    }
    c += ts;
  }
  return true;
}

}  // namespace aploop::vo
