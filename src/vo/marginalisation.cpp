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
  // Removed scalar blocks that share no residual with another removed
  // scalar (a feature's inverse depth: each bearing term has one) form a
  // diagonal part of H_mm; they come first and are eliminated one at a time,
  // so the dense pseudo-inverse is only over the rest (the old keyframe's
  // states), not over every depth (issue 14: the dense version cost the
  // window more than its solve).
  std::map<const double*, int> scalars_in_term;
  const auto scalar_removed = [&](const ParameterBlock& b) {
    return b.tangent_size() == 1 && is_removed(b.data);
  };
  for (const auto& t : terms) {
    int count = 0;
    for (const auto& b : t.blocks) count += scalar_removed(b) ? 1 : 0;
    for (const auto& b : t.blocks) {
      if (scalar_removed(b)) scalars_in_term[b.data] = std::max(scalars_in_term[b.data], count);
    }
  }
  const auto single = [&](const ParameterBlock& b) {
    return scalar_removed(b) && scalars_in_term[b.data] == 1;
  };
  std::stable_partition(removed.begin(), removed.end(), single);
  int m = 0, n = 0, m_single = 0;
  for (const auto& b : removed) {
    column[b.data] = m;
    m += b.tangent_size();
    if (single(b)) m_single = m;
  }
  for (const auto& b : kept) {
    column[b.data] = m + n;
    n += b.tangent_size();
  }
  ReducedSystem out;
  out.kept = kept;
  if (kept.empty()) return out;
  // H = J^T J accumulated term by term over the term's own blocks (a dense
  // J over every column made this O(terms * columns^2)).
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
    double w = 1;
    if (t.loss != nullptr) {
      // First-order robust weighting (Triggs et al.'s correction without the
      // second-order term): an outlier keeps only the information its
      // down-weighted residual has in the solve.
      double rho[3];
      t.loss->Evaluate(r.squaredNorm(), rho);
      w = std::sqrt(std::max(rho[1], 0.0));
    }
    r *= w;
    // The term's own columns only, then scattered into H and g.
    std::vector<int> offset;
    int width = 0;
    for (const auto& b : t.blocks) {
      offset.push_back(width);
      width += b.tangent_size();
    }
    Eigen::MatrixXd J(rows, width);
    for (std::size_t k = 0; k < t.blocks.size(); ++k) {
      J.middleCols(offset[k], t.blocks[k].tangent_size()) = w * to_tangent(t.blocks[k], ambient[k]);
    }
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd Jtr = J.transpose() * r;
    for (std::size_t k = 0; k < t.blocks.size(); ++k) {
      const int ck = column[t.blocks[k].data], tk = t.blocks[k].tangent_size();
      g.segment(ck, tk) += Jtr.segment(offset[k], tk);
      for (std::size_t l = 0; l < t.blocks.size(); ++l) {
        const int cl = column[t.blocks[l].data], tl = t.blocks[l].tangent_size();
        H.block(ck, cl, tk, tl) += JtJ.block(offset[k], offset[l], tk, tl);
      }
    }
  }
  // Pseudo-inverses below relative_eps of H_mm's largest diagonal entry are
  // taken as no information (a depth seen once, say).
  const double top = m > 0 ? std::max(H.diagonal().head(m).maxCoeff(), 0.0) : 0.0;
  const auto pseudo_inverse = [&](const Eigen::MatrixXd& A) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (A + A.transpose()));
    Eigen::VectorXd inv = es.eigenvalues();
    for (Eigen::Index i = 0; i < inv.size(); ++i) {
      inv(i) = inv(i) > relative_eps * top && inv(i) > 0 ? 1 / inv(i) : 0;
    }
    return Eigen::MatrixXd(es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose());
  };
  // Stage 1: the single blocks, each against the rest of the matrix.
  for (const auto& b : removed) {
    const int c = column[b.data], ts = b.tangent_size();
    if (c >= m_single) break;
    const Eigen::MatrixXd inv = pseudo_inverse(H.block(c, c, ts, ts));
    const int rest = m + n - m_single;
    const Eigen::MatrixXd Hrc = H.block(m_single, c, rest, ts);
    H.bottomRightCorner(rest, rest).noalias() -= Hrc * inv * Hrc.transpose();
    g.tail(rest).noalias() -= Hrc * (inv * g.segment(c, ts));
  }
  // Stage 2: the coupled removed blocks, by one dense pseudo-inverse.
  const int mc = m - m_single;
  Eigen::MatrixXd Hs = H.bottomRightCorner(n, n);
  Eigen::VectorXd gs = g.tail(n);
  if (mc > 0) {
    const Eigen::MatrixXd Hmm_inv = pseudo_inverse(H.block(m_single, m_single, mc, mc));
    const Eigen::MatrixXd Hkm = H.block(m, m_single, n, mc);
    Hs.noalias() -= Hkm * Hmm_inv * Hkm.transpose();
    gs.noalias() -= Hkm * (Hmm_inv * g.segment(m_single, mc));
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
