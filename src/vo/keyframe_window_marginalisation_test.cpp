// Marginalisation keeps the information of a solved problem (issue 14, a
// "done when" test). The same keyframes of the synthetic street (noisy IMU
// and bearings, so the solution is not the truth) go into two windows solved
// to convergence: one large enough to keep them all, one a keyframe smaller,
// which marginalises the oldest keyframe (with the depths anchored in it)
// into its prior. The remaining states keep the full problem's estimate and,
// as information, its Schur complement of the oldest keyframe (to 1e-13;
// this holds with first-estimate Jacobians on or off, as the prior is taken
// at the current values either way). That checks which residuals the prior
// takes (bearings of the features anchored in the marginalised keyframe, its
// IMU factor, the first keyframe's gauge and bias priors), the prior's
// Jacobians and quaternion blocks, and that restarted features do not count
// their observations again. After one more keyframe the suspects of the
// urban drift show: the prior's states re-linearised elsewhere (0.27 sigma
// off the full window; 0.01 with first-estimate Jacobians) and the restart
// of the features whose anchor was marginalised (0.9 sigma).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdlib>
#include <iostream>
#include <random>
#include <set>
#include <vector>

#include "aploop/core/lie.hpp"
#include "keyframe_window.hpp"
#include "synthetic_street.hpp"

namespace aploop::vo {
namespace {

constexpr int kStates = 15;  // per keyframe: dphi, p, v, bg, ba

struct KeyframeInput {
  double t = 0;
  NavState guess;
  std::vector<KeyframeObservation> observations;
};

Eigen::Isometry3d street_body_cam() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.05, 0, 0.02);
  return T;
}

// Keyframes every 0.25 s from t = 0: bearings with 2 mrad of noise, the
// guesses off the truth by centimetres and 10 % in speed, the point guesses
// off by 5 %.
std::vector<KeyframeInput> street_keyframes(int count) {
  const Eigen::Isometry3d T_body_cam = street_body_cam();
  const auto walls = street::walls(300);
  std::mt19937 rng(11);
  std::normal_distribution<double> n01;
  std::vector<KeyframeInput> out;
  for (int k = 0; k < count; ++k) {
    KeyframeInput in;
    in.t = 0.25 * k;
    const street::TruthState s = street::at(in.t);
    in.guess.R = s.R * Eigen::AngleAxisd(0.002 * std::sin(k), Eigen::Vector3d::UnitY());
    in.guess.p = s.p + Eigen::Vector3d(0.04 * std::sin(k), -0.02, 0.01 * std::cos(k));
    in.guess.v = 0.9 * s.v;
    for (std::size_t i = 0; i < walls.size(); ++i) {
      const Eigen::Vector3d body = s.R.transpose() * (walls[i] - s.p);
      const Eigen::Vector3d cam = T_body_cam.inverse() * body;
      if (cam.norm() > 12) continue;
      Eigen::Vector3d noise;
      for (int a = 0; a < 3; ++a) noise(a) = 0.002 * n01(rng);
      KeyframeObservation o;
      o.track_id = static_cast<std::int32_t>(i);
      o.bearing = (cam.normalized() + noise).normalized();
      o.point_world = s.p + 1.05 * (walls[i] - s.p);
      in.observations.push_back(o);
    }
    out.push_back(std::move(in));
  }
  return out;
}

// A window solved to convergence with exact marginalisation (no anchor
// hand-over, no depth shift: the depths anchored in the marginalised
// keyframe go into the prior with all their observations, once).
WindowOptions solved_window(int size, bool first_estimates = true, bool hand_over = false) {
  WindowOptions o;
  o.first_estimate_jacobians = first_estimates;
  o.hand_over_anchors = hand_over;
  o.reanchor_on_used_observations = false;
  o.size = size;
  o.iterations = 100;  // to convergence: the test is about the prior, not the solver's cap
  return o;
}

void feed(KeyframeWindow& w, const std::vector<KeyframeInput>& inputs, std::size_t begin,
          std::size_t end, const std::vector<ImuSample>& imu) {
  for (std::size_t k = begin; k < end; ++k) {
    const WindowSolveStats st = w.add(inputs[k].t, inputs[k].guess, inputs[k].observations, imu);
    if (k > 0) {
      EXPECT_TRUE(st.converged) << "keyframe " << k;
    }
  }
}

// The information of the states after the first `m` once those are
// eliminated: H_kk - H_km H_mm^-1 H_mk.
Eigen::MatrixXd schur_out_first(const Eigen::MatrixXd& H, int m) {
  const int n = static_cast<int>(H.rows()) - m;
  const Eigen::MatrixXd Hmm = H.topLeftCorner(m, m);
  const Eigen::MatrixXd Hkm = H.bottomLeftCorner(n, m);
  return H.bottomRightCorner(n, n) - Hkm * Hmm.ldlt().solve(Hkm.transpose());
}

struct StateGap {
  double rotation = 0, position = 0, velocity = 0, gyro_bias = 0, accel_bias = 0;
};

StateGap gap(const NavState& a, const NavState& b) {
  return {so3::log(Eigen::Quaterniond(a.R.transpose() * b.R)).norm(), (a.p - b.p).norm(),
          (a.v - b.v).norm(), (a.bg - b.bg).norm(), (a.ba - b.ba).norm()};
}

// Every state of `marg` against the full window's, `offset` keyframes later
// in the full one.
StateGap worst_gap(const KeyframeWindow& marg, const KeyframeWindow& full, std::size_t offset) {
  StateGap worst;
  for (std::size_t k = 0; k < marg.size(); ++k) {
    EXPECT_DOUBLE_EQ(marg.stamp(k), full.stamp(k + offset));
    const StateGap g = gap(marg.state(k), full.state(k + offset));
    worst.rotation = std::max(worst.rotation, g.rotation);
    worst.position = std::max(worst.position, g.position);
    worst.velocity = std::max(worst.velocity, g.velocity);
    worst.gyro_bias = std::max(worst.gyro_bias, g.gyro_bias);
    worst.accel_bias = std::max(worst.accel_bias, g.accel_bias);
  }
  return worst;
}

// The gap of every state of `marg` from the full window's (`offset`
// keyframes later there), in the full window's own uncertainty: sqrt(d^T
// Lambda d) with Lambda the full window's information of those states (its
// older keyframes eliminated). Below 1: within the estimate's 1-sigma
// ellipsoid.
double mahalanobis_gap(const KeyframeWindow& marg, KeyframeWindow& full, std::size_t offset) {
  const int n = static_cast<int>(marg.size()) * kStates;
  Eigen::VectorXd d(n);
  for (std::size_t k = 0; k < marg.size(); ++k) {
    const NavState a = full.state(k + offset), b = marg.state(k);
    d.segment<kStates>(static_cast<Eigen::Index>(k) * kStates)
        << so3::log(Eigen::Quaterniond(a.R.transpose() * b.R)),
        b.p - a.p, b.v - a.v, b.bg - a.bg, b.ba - a.ba;
  }
  const Eigen::MatrixXd info =
      schur_out_first(full.information(), static_cast<int>(offset) * kStates);
  return std::sqrt(d.dot(info * d));
}

void print(const char* what, const StateGap& g) {
  std::cout << "  " << what << ": rotation " << g.rotation << " rad, position " << g.position
            << " m, velocity " << g.velocity << " m/s, gyro bias " << g.gyro_bias
            << " rad/s, accel bias " << g.accel_bias << " m/s^2\n";
}

// Relative gap of two symmetric matrices, and the worst relative gap of
// their diagonals.
std::pair<double, double> matrix_gap(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  double diag = 0;
  for (int i = 0; i < a.rows(); ++i) {
    diag = std::max(diag, std::abs(a(i, i) - b(i, i)) / std::abs(b(i, i)));
  }
  return {(a - b).norm() / b.norm(), diag};
}

constexpr int kSize = 5;  // the marginalising window; the full one holds kSize + 2

class KeyframeWindowMarginalisation : public ::testing::Test {
 protected:
  void SetUp() override {
    const PreintegrationNoise noise;
    imu_ = street::imu(3.0, noise.gyro_noise_density, noise.accel_noise_density, 5);
    inputs_ = street_keyframes(kSize + 2);
  }
  std::vector<ImuSample> imu_;
  std::vector<KeyframeInput> inputs_;
  KeyframeWindow full_{street_body_cam(), Eigen::Vector3d(0, 0, -street::kG),
                       solved_window(kSize + 2)};
  KeyframeWindow marg_{street_body_cam(), Eigen::Vector3d(0, 0, -street::kG), solved_window(kSize)};
};

TEST_F(KeyframeWindowMarginalisation, KeepsTheEstimateAndTheInformationOfTheSolvedWindow) {
  feed(full_, inputs_, 0, kSize + 1, imu_);
  feed(marg_, inputs_, 0, kSize + 1, imu_);
  ASSERT_EQ(full_.marginalised(), 0u);
  ASSERT_EQ(marg_.marginalised(), 1u);
  ASSERT_EQ(marg_.size(), static_cast<std::size_t>(kSize));

  // The information: the prior plus the kept residuals against the full
  // problem's Schur complement of its oldest keyframe (and of every depth).
  const Eigen::MatrixXd expected = schur_out_first(full_.information(), kStates);
  const Eigen::MatrixXd got = marg_.information();
  ASSERT_EQ(got.rows(), expected.rows());
  const auto [info_gap, info_diag] = matrix_gap(got, expected);
  // ... and as covariance, where the weak directions (the scale) show.
  const Eigen::MatrixXd cov_full =
      full_.information().inverse().bottomRightCorner(kSize * kStates, kSize * kStates);
  const auto [cov_gap, cov_diag] = matrix_gap(got.inverse(), cov_full);
  const int vx = kStates * (kSize - 1) + 6;  // the newest keyframe's v_x
  const double sigma_vx = std::sqrt(cov_full(vx, vx));
  // The covariance can agree only as well as double rounding of an
  // information this ill-conditioned allows: a relative change of ~1e-16 in
  // it (any other summation order of the same residuals) moves the
  // covariance by up to the condition number times that. The marginalising
  // code before issue 14's faster reduce() met 1e-6 in one order (5.1e-7)
  // and missed it when the same residuals were summed in reverse (2.6e-6).
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(expected);
  const double cond = es.eigenvalues().maxCoeff() / es.eigenvalues().minCoeff();
  const double rounding = 1e-15 * cond;
  std::cout << "  information: relative gap " << info_gap << ", worst diagonal " << info_diag
            << "; covariance: relative gap " << cov_gap << ", worst diagonal " << cov_diag
            << " (condition number " << cond << ", rounding bound " << rounding
            << "); newest sigma(v_x) " << sigma_vx << " m/s\n";
  EXPECT_LT(info_gap, 1e-6);
  EXPECT_LT(info_diag, 1e-6);
  EXPECT_LT(cov_gap, rounding);
  EXPECT_LT(cov_diag, rounding);

  // The estimate: the full window's solution is the reduced problem's
  // optimum, so solving again must not move it.
  const StateGap before = worst_gap(marg_, full_, 1);
  EXPECT_EQ(before.position, 0.0);  // same solves so far
  const WindowSolveStats again = marg_.solve();
  EXPECT_TRUE(again.converged);
  const StateGap after = worst_gap(marg_, full_, 1);
  print("re-solved with the prior against the full window", after);
  EXPECT_LT(after.rotation, 1e-7);
  EXPECT_LT(after.position, 1e-6);
  EXPECT_LT(after.velocity, 1e-6);
  EXPECT_LT(after.gyro_bias, 1e-8);
  EXPECT_LT(after.accel_bias, 1e-6);
}

TEST_F(KeyframeWindowMarginalisation,
       FirstEstimateJacobiansKeepTheFullSolutionAfterTheNextKeyframe) {
  // One more keyframe, which sees none of the features of the marginalised
  // one (so both windows have the same measurements): the marginalising
  // window solves it against the prior, linearised at the last solution,
  // the full one with every residual re-linearised. They differ by the
  // removed residuals' nonlinearity, large along the scale, which a 1.25 s
  // street window barely observes (sigma of the newest speed 6.8 m/s). With
  // the Jacobians of the prior's states at their first estimates the two
  // agree to 0.01 sigma of the full window; re-linearising those states
  // elsewhere (the window before issue 14's fix) put them 0.27 sigma and
  // 1.9 m away.
  auto& last = inputs_[kSize + 1].observations;
  std::set<std::int32_t> first_seen;
  for (const auto& o : inputs_[0].observations) first_seen.insert(o.track_id);
  std::erase_if(last, [&](const auto& o) { return first_seen.count(o.track_id) > 0; });
  ASSERT_GT(last.size(), 20u);
  KeyframeWindow relinearised{street_body_cam(), Eigen::Vector3d(0, 0, -street::kG),
                              solved_window(kSize, false)};
  feed(full_, inputs_, 0, kSize + 2, imu_);
  feed(marg_, inputs_, 0, kSize + 2, imu_);
  feed(relinearised, inputs_, 0, kSize + 2, imu_);
  ASSERT_EQ(marg_.marginalised(), 2u);
  const double d = mahalanobis_gap(marg_, full_, 2), dr = mahalanobis_gap(relinearised, full_, 2);
  print("first-estimate Jacobians against the full window", worst_gap(marg_, full_, 2));
  print("re-linearised against the full window", worst_gap(relinearised, full_, 2));
  std::cout << "  in the full window's sigmas: " << d << " (first estimates), " << dr
            << " (re-linearised)\n";
  EXPECT_LT(d, 0.05);
  EXPECT_GT(dr, 0.1);  // what the first estimates fix
}

TEST_F(KeyframeWindowMarginalisation, AnchorHandOverKeepsTheScaleOfTheFeaturesLinks) {
  // The next keyframe sees features of the marginalised one. Started again
  // (their depths marginalised, the default), their new observations lose
  // every link to the earlier ones, which only the full window keeps: 0.9
  // sigma off it, 0.38 m and 0.25 m/s. Handed over to the next keyframe
  // that saw them (hand_over_anchors), they lose the old anchor's view only:
  // closer in position and speed (the scale; 0.12 m, 0.08 m/s), but further
  // in attitude and gyro bias (2.1 sigma in all), which that view held. On
  // the rendered street the hand-over made the window swing, so it is off.
  KeyframeWindow restarted{street_body_cam(), Eigen::Vector3d(0, 0, -street::kG),
                           solved_window(kSize)};
  KeyframeWindow handed{street_body_cam(), Eigen::Vector3d(0, 0, -street::kG),
                        solved_window(kSize, true, true)};
  WindowOptions shift = solved_window(kSize);
  shift.reanchor_on_used_observations = true;  // VINS-Mono's depth shift, for the record
  KeyframeWindow shifted{street_body_cam(), Eigen::Vector3d(0, 0, -street::kG), shift};
  feed(full_, inputs_, 0, kSize + 2, imu_);
  feed(restarted, inputs_, 0, kSize + 2, imu_);
  feed(handed, inputs_, 0, kSize + 2, imu_);
  feed(shifted, inputs_, 0, kSize + 2, imu_);
  const StateGap r = worst_gap(restarted, full_, 2), h = worst_gap(handed, full_, 2);
  print("restarted features against the full window", r);
  print("handed-over anchors against the full window", h);
  print("depth shift (observations counted twice) against the full window",
        worst_gap(shifted, full_, 2));
  std::cout << "  in the full window's sigmas: " << mahalanobis_gap(restarted, full_, 2)
            << " (restarted), " << mahalanobis_gap(handed, full_, 2) << " (handed over), "
            << mahalanobis_gap(shifted, full_, 2) << " (depth shift)\n";
  EXPECT_LT(h.position, 0.5 * r.position);
  EXPECT_LT(h.velocity, 0.5 * r.velocity);
}

}  // namespace
}  // namespace aploop::vo
