// Marginalisation keeps the information of a solved problem (issue 14): the
// prior left by marginalising a state gives the remaining states the same
// marginal covariance as the full problem, and solving the reduced problem
// gives the full problem's solution. On a linear problem (exact) and on a
// small nonlinear one with a quaternion block (through its manifold).
#include "marginalisation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "aploop/core/lie.hpp"
#include "imu_factor.hpp"

namespace aploop::vo {
namespace {

// r = sum_k A_k x_k - b over its blocks.
class LinearCost : public ceres::CostFunction {
 public:
  LinearCost(std::vector<Eigen::MatrixXd> A, Eigen::VectorXd b)
      : A_(std::move(A)), b_(std::move(b)) {
    for (const auto& a : A_) mutable_parameter_block_sizes()->push_back(static_cast<int>(a.cols()));
    set_num_residuals(static_cast<int>(b_.size()));
  }
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    Eigen::Map<Eigen::VectorXd> res(r, b_.size());
    res = -b_;
    for (std::size_t k = 0; k < A_.size(); ++k) {
      res += A_[k] * Eigen::Map<const Eigen::VectorXd>(x[k], A_[k].cols());
      if (J != nullptr && J[k] != nullptr) {
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            J[k], A_[k].rows(), A_[k].cols()) = A_[k];
      }
    }
    return true;
  }

 private:
  std::vector<Eigen::MatrixXd> A_;
  Eigen::VectorXd b_;
};

// Dense tangent-space Gauss-Newton information of a problem at its values.
Eigen::MatrixXd information(ceres::Problem& problem, const std::vector<double*>& order) {
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = order;
  ceres::CRSMatrix crs;
  problem.Evaluate(eo, nullptr, nullptr, nullptr, &crs);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) J(r, crs.cols[k]) = crs.values[k];
  }
  return J.transpose() * J;
}

TEST(Marginalisation, LinearProblemKeepsTheMarginalCovarianceAndTheSolution) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n01;
  auto random = [&](int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) m(i, j) = n01(rng);
    return m;
  };
  // x0 (2) - x1 (3) - x2 (2): a chain with x0 also tied to x2.
  double x0[2] = {0, 0}, x1[3] = {0, 0, 0}, x2[2] = {0, 0};
  std::vector<std::unique_ptr<LinearCost>> costs;
  struct Term {
    std::vector<double*> blocks;
    std::vector<int> sizes;
  };
  std::vector<Term> layout = {{{x0}, {2}},        {{x0, x1}, {2, 3}}, {{x0, x2}, {2, 2}},
                              {{x1, x2}, {3, 2}}, {{x1}, {3}},        {{x2}, {2}}};
  for (const auto& t : layout) {
    std::vector<Eigen::MatrixXd> A;
    for (int s : t.sizes) A.push_back(random(4, s));
    costs.push_back(std::make_unique<LinearCost>(A, random(4, 1)));
  }
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem full(po);
  for (std::size_t i = 0; i < layout.size(); ++i)
    full.AddResidualBlock(costs[i].get(), nullptr, layout[i].blocks);
  const Eigen::MatrixXd H = information(full, {x0, x1, x2});
  const Eigen::MatrixXd cov_full = H.inverse();

  // Marginalise x0 at the zero linearisation point (any point: linear).
  std::vector<ResidualTerm> terms;
  for (std::size_t i = 0; i < 3; ++i) {
    ResidualTerm t{costs[i].get(), nullptr, {}};
    for (std::size_t k = 0; k < layout[i].blocks.size(); ++k) {
      t.blocks.push_back({layout[i].blocks[k], layout[i].sizes[k], BlockKind::euclidean});
    }
    terms.push_back(t);
  }
  LinearPrior prior = marginalise(terms, {x0});
  ASSERT_EQ(prior.blocks.size(), 2u);
  EXPECT_EQ(prior.blocks[0].data, x1);
  EXPECT_EQ(prior.blocks[1].data, x2);
  LinearPriorCost prior_cost(prior);
  ceres::Problem reduced(po);
  reduced.AddResidualBlock(&prior_cost, nullptr, {x1, x2});
  for (std::size_t i = 3; i < layout.size(); ++i)
    reduced.AddResidualBlock(costs[i].get(), nullptr, layout[i].blocks);
  const Eigen::MatrixXd H_reduced = information(reduced, {x1, x2});
  const Eigen::MatrixXd cov_reduced = H_reduced.inverse();
  EXPECT_LT((cov_reduced - cov_full.bottomRightCorner(5, 5)).norm(), 1e-9 * cov_full.norm());

  // Solutions: the reduced problem's minimum is the full one's on x1, x2.
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.logging_type = ceres::SILENT;
  // Both to their exact minimum (linear problems: Ceres' default tolerances
  // stop a relative 1e-6 short of it).
  so.function_tolerance = so.gradient_tolerance = so.parameter_tolerance = 1e-16;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &reduced, &summary);
  const Eigen::Vector3d x1_reduced(x1[0], x1[1], x1[2]);
  const Eigen::Vector2d x2_reduced(x2[0], x2[1]);
  ceres::Solve(so, &full, &summary);
  EXPECT_LT((x1_reduced - Eigen::Vector3d(x1[0], x1[1], x1[2])).norm(), 1e-8);
  EXPECT_LT((x2_reduced - Eigen::Vector2d(x2[0], x2[1])).norm(), 1e-8);
}

TEST(Marginalisation, ImuChainMarginalisingTheFirstKeyframeKeepsTheOthersCovariance) {
  // Three keyframes joined by IMU factors (constant acceleration and turn
  // rate), a prior on the first; marginalising the first must leave the
  // second and third with the covariance the full problem gives them,
  // through the quaternion blocks' tangent spaces.
  const Eigen::Vector3d g(0, 0, -9.81);
  PreintegrationNoise noise;
  std::vector<ImuPreintegration> pre;
  struct Kf {
    double q[4], p[3], sb[9];
  };
  std::vector<Kf> kf(3);
  NavState s;
  s.R = so3::exp(Eigen::Vector3d(0.1, -0.2, 0.3));
  s.v = Eigen::Vector3d(0.5, 0.1, 0);
  const Eigen::Vector3d w(0.2, -0.1, 0.4), a(0.3, 0.2, 9.9);
  auto store = [](const NavState& n, Kf& k) {
    const Eigen::Quaterniond q(n.R);
    k.q[0] = q.x(), k.q[1] = q.y(), k.q[2] = q.z(), k.q[3] = q.w();
    for (int i = 0; i < 3; ++i) {
      k.p[i] = n.p(i);
      k.sb[i] = n.v(i);
      k.sb[3 + i] = k.sb[6 + i] = 0;
    }
  };
  store(s, kf[0]);
  for (int k = 1; k < 3; ++k) {
    ImuPreintegration p(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), noise);
    for (int i = 0; i < 100; ++i) {
      // Truth by the same steps: the residuals are zero at the states.
      const double dt = 0.005;
      s.p += s.v * dt + 0.5 * (g + s.R * a) * dt * dt;
      s.v += (g + s.R * a) * dt;
      s.R = s.R * so3::exp(w * dt);
      p.integrate(w, a, dt);
    }
    store(s, kf[static_cast<std::size_t>(k)]);
    pre.push_back(p);
  }
  ImuFactor f01(pre[0], g), f12(pre[1], g);
  // A prior on the first state (all 15 tangent directions).
  LinearPrior first;
  first.blocks = {{kf[0].q, 4, BlockKind::quaternion},
                  {kf[0].p, 3, BlockKind::euclidean},
                  {kf[0].sb, 9, BlockKind::euclidean}};
  first.x0 = {std::vector<double>(kf[0].q, kf[0].q + 4), std::vector<double>(kf[0].p, kf[0].p + 3),
              std::vector<double>(kf[0].sb, kf[0].sb + 9)};
  first.J = 100.0 * Eigen::MatrixXd::Identity(15, 15);
  first.e0 = Eigen::VectorXd::Zero(15);
  LinearPriorCost first_cost(first);
  RightQuaternionManifold manifold;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  auto blocks = [&](int i, int j) {
    return std::vector<double*>{kf[i].q, kf[i].p, kf[i].sb, kf[j].q, kf[j].p, kf[j].sb};
  };
  ceres::Problem full(po);
  full.AddResidualBlock(&first_cost, nullptr, {kf[0].q, kf[0].p, kf[0].sb});
  full.AddResidualBlock(&f01, nullptr, blocks(0, 1));
  full.AddResidualBlock(&f12, nullptr, blocks(1, 2));
  for (auto& k : kf) full.SetManifold(k.q, &manifold);
  std::vector<double*> order;
  for (auto& k : kf) order.insert(order.end(), {k.q, k.p, k.sb});
  const Eigen::MatrixXd cov_full = information(full, order).inverse();

  auto pb = [](Kf& k) {
    return std::vector<ParameterBlock>{{k.q, 4, BlockKind::quaternion},
                                       {k.p, 3, BlockKind::euclidean},
                                       {k.sb, 9, BlockKind::euclidean}};
  };
  std::vector<ParameterBlock> b01 = pb(kf[0]);
  for (const auto& b : pb(kf[1])) b01.push_back(b);
  const LinearPrior prior = marginalise(
      {{&first_cost, nullptr, first.blocks}, {&f01, nullptr, b01}}, {kf[0].q, kf[0].p, kf[0].sb});
  ASSERT_EQ(prior.blocks.size(), 3u);
  EXPECT_EQ(prior.J.rows(), 15);  // full rank: the first prior made every direction observable
  LinearPriorCost prior_cost(prior);
  ceres::Problem reduced(po);
  reduced.AddResidualBlock(&prior_cost, nullptr, {kf[1].q, kf[1].p, kf[1].sb});
  reduced.AddResidualBlock(&f12, nullptr, blocks(1, 2));
  for (int k = 1; k < 3; ++k) reduced.SetManifold(kf[static_cast<std::size_t>(k)].q, &manifold);
  const Eigen::MatrixXd cov_reduced =
      information(reduced, {order.begin() + 3, order.end()}).inverse();
  const Eigen::MatrixXd expected = cov_full.bottomRightCorner(30, 30);
  EXPECT_LT((cov_reduced - expected).norm(), 1e-6 * expected.norm())
      << "largest difference " << (cov_reduced - expected).cwiseAbs().maxCoeff();
}

TEST(Marginalisation, NothingKeptGivesAnEmptyPrior) {
  double x[2] = {1, 2};
  LinearCost c({Eigen::MatrixXd::Identity(2, 2)}, Eigen::VectorXd::Zero(2));
  const auto prior = marginalise({{&c, nullptr, {{x, 2, BlockKind::euclidean}}}}, {x});
  EXPECT_TRUE(prior.blocks.empty());
}

}  // namespace
}  // namespace aploop::vo
