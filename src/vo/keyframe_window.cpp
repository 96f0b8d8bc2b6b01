#include "keyframe_window.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>

#include "aploop/core/cpu_time.hpp"
#include "aploop/core/error.hpp"
#include "aploop/core/stopwatch.hpp"
#include "aploop/core/validate.hpp"
#include "bearing_factor.hpp"
#include "first_estimate_cost.hpp"
#include "imu_factor.hpp"
#include "marginalisation.hpp"

namespace aploop::vo {
namespace {

struct Keyframe {
  std::int64_t seq = 0;
  double t = 0;
  double q[4] = {0, 0, 0, 1};
  double p[3] = {0, 0, 0};
  double sb[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};  // v, bg, ba
  std::map<std::int32_t, Eigen::Vector3d> obs;
  std::unique_ptr<ImuFactor> imu_from_prev;  // null for the oldest / first
  // The first estimate: the state when the keyframe first entered the
  // marginalisation prior; its residuals' Jacobians are taken there
  // (first_estimate_cost.hpp) when options.first_estimate_jacobians.
  bool has_first = false;
  double q0[4] = {0, 0, 0, 1};
  double p0[3] = {0, 0, 0};
  double sb0[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};

  void freeze_first_estimate() {
    if (has_first) return;
    std::copy(q, q + 4, q0);
    std::copy(p, p + 3, p0);
    std::copy(sb, sb + 9, sb0);
    has_first = true;
  }

  void set(const NavState& s) {
    const Eigen::Quaterniond qq(s.R);
    q[0] = qq.x();
    q[1] = qq.y();
    q[2] = qq.z();
    q[3] = qq.w();
    for (int a = 0; a < 3; ++a) {
      p[a] = s.p(a);
      sb[a] = s.v(a);
      sb[3 + a] = s.bg(a);
      sb[6 + a] = s.ba(a);
    }
  }
  [[nodiscard]] NavState get() const {
    NavState s;
    s.R = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
    s.p = Eigen::Vector3d(p[0], p[1], p[2]);
    s.v = Eigen::Vector3d(sb[0], sb[1], sb[2]);
    s.bg = Eigen::Vector3d(sb[3], sb[4], sb[5]);
    s.ba = Eigen::Vector3d(sb[6], sb[7], sb[8]);
    return s;
  }
  [[nodiscard]] Eigen::Isometry3d pose() const {
    const NavState s = get();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = s.R;
    T.translation() = s.p;
    return T;
  }
};

struct Feature {
  std::int64_t anchor_seq = -1;  // -1: waiting for a keyframe to anchor in
  std::int64_t min_seq = 0;      // observations before this keyframe are not used
  Eigen::Vector3d anchor_bearing = Eigen::Vector3d::UnitX();
  Eigen::Vector3d point_world = Eigen::Vector3d::Zero();  // guess while waiting
  double rho = 0;
};

ParameterBlock quat(double* d) { return {d, 4, BlockKind::quaternion}; }
ParameterBlock vec(double* d, int n) { return {d, n, BlockKind::euclidean}; }

}  // namespace

struct KeyframeWindow::Impl {
  Eigen::Isometry3d T_body_cam;
  Eigen::Vector3d gravity;
  WindowOptions options;
  std::deque<std::unique_ptr<Keyframe>> kfs;
  std::map<std::int32_t, Feature> features;
  std::int64_t next_seq = 0;
  std::size_t marginalised = 0;
  int prior_rank = 0;  // rows of the last marginalisation's prior
  // Priors: the first keyframe's gauge and bias priors (until it is
  // marginalised), then the marginalisation's.
  std::vector<std::unique_ptr<LinearPriorCost>> priors;
  ceres::HuberLoss huber;
  RightQuaternionManifold manifold;

  Impl(const Eigen::Isometry3d& body_cam, const Eigen::Vector3d& g, const WindowOptions& o)
      : T_body_cam(body_cam), gravity(g), options(o), huber(o.huber_sigmas) {}

  Keyframe* find(std::int64_t seq) {
    for (auto& k : kfs) {
      if (k->seq == seq) return k.get();
    }
    return nullptr;
  }

  // rho of a world point seen from keyframe k's camera (0 when behind or degenerate).
  [[nodiscard]] double rho_from(const Keyframe& k, const Eigen::Vector3d& X) const {
    const Eigen::Vector3d c = (k.pose() * T_body_cam).inverse() * X;
    const double d = c.norm();
    return d > 1e-6 ? 1.0 / d : 0.0;
  }

  [[nodiscard]] Eigen::Vector3d world_point(const Feature& f) const {
    for (const auto& k : kfs) {
      if (k->seq == f.anchor_seq) {
        return k->pose() * T_body_cam * (f.anchor_bearing / std::max(f.rho, 1e-9));
      }
    }
    return f.point_world;
  }

  void anchor_waiting(Keyframe& k, const std::vector<KeyframeObservation>& observations) {
    for (const auto& o : observations) {
      auto it = features.find(o.track_id);
      if (it == features.end()) {
        if (!o.point_world) continue;
        Feature f;
        f.point_world = *o.point_world;
        it = features.emplace(o.track_id, f).first;
      }
      Feature& f = it->second;
      if (f.anchor_seq >= 0) continue;
      const double rho = rho_from(k, f.point_world);
      if (!(rho > 0) || !std::isfinite(rho)) continue;
      f.anchor_seq = k.seq;
      f.min_seq = k.seq;
      f.anchor_bearing = o.bearing;
      f.rho = rho;
    }
  }

  void add_priors_for_first(Keyframe& k) {
    // Position (3) and yaw (1) pin the gauge; the biases around the guess.
    LinearPrior pose;
    pose.blocks = {quat(k.q), vec(k.p, 3)};
    pose.x0 = {std::vector<double>(k.q, k.q + 4), std::vector<double>(k.p, k.p + 3)};
    pose.J = Eigen::MatrixXd::Zero(4, 6);
    const NavState s = k.get();
    // World yaw of the right perturbation R Exp(dphi): (R dphi)_z.
    pose.J.block<1, 3>(0, 0) = s.R.row(2) / options.gauge_sigma;
    pose.J.block<3, 3>(1, 3) = Eigen::Matrix3d::Identity() / options.gauge_sigma;
    pose.e0 = Eigen::VectorXd::Zero(4);
    priors.push_back(std::make_unique<LinearPriorCost>(pose));
    LinearPrior bias;
    bias.blocks = {vec(k.sb, 9)};
    bias.x0 = {std::vector<double>(k.sb, k.sb + 9)};
    bias.J = Eigen::MatrixXd::Zero(6, 9);
    bias.J.block<3, 3>(0, 3) = Eigen::Matrix3d::Identity() / options.gyro_bias_sigma;
    bias.J.block<3, 3>(3, 6) = Eigen::Matrix3d::Identity() / options.accel_bias_sigma;
    bias.e0 = Eigen::VectorXd::Zero(6);
    priors.push_back(std::make_unique<LinearPriorCost>(bias));
  }

  struct Terms {
    std::vector<std::unique_ptr<ceres::CostFunction>> owned;
    std::vector<ResidualTerm> list;
    std::vector<std::pair<std::int32_t, Keyframe*>> bearing_obs;  // per bearing term
    std::vector<std::size_t> bearing_index;
  };

  // `cost` with its Jacobians at the first estimates of the keyframes that
  // have one (block k: first[k].second of keyframe first[k].first), or as
  // it is when none has one or the option is off.
  const ceres::CostFunction* first_estimates(
      Terms& t, const ceres::CostFunction* cost,
      const std::vector<std::pair<const Keyframe*, const double*>>& first,
      std::vector<BlockKind> kinds) const {
    if (!options.first_estimate_jacobians) return cost;
    std::vector<const double*> at;
    bool any = false;
    for (const auto& [k, value] : first) {
      const bool use = k != nullptr && k->has_first;
      at.push_back(use ? value : nullptr);
      any |= use;
    }
    if (!any) return cost;
    t.owned.push_back(std::make_unique<FirstEstimateCost>(cost, std::move(kinds), std::move(at)));
    return t.owned.back().get();
  }

  // Every residual of the window; with `only_seq` >= 0 only those touching
  // that keyframe (and its anchored features).
  Terms collect(std::int64_t only_seq) {
    Terms t;
    for (auto& p : priors) {
      bool touches = only_seq < 0;
      if (!touches) {
        const Keyframe* k = find(only_seq);
        for (const auto& b : p->prior().blocks) {
          touches |= b.data == k->q || b.data == k->p || b.data == k->sb;
        }
      }
      if (touches) t.list.push_back({p.get(), nullptr, p->prior().blocks});
    }
    for (std::size_t i = 1; i < kfs.size(); ++i) {
      Keyframe& a = *kfs[i - 1];
      Keyframe& b = *kfs[i];
      if (b.imu_from_prev == nullptr) continue;
      if (only_seq >= 0 && a.seq != only_seq && b.seq != only_seq) continue;
      t.list.push_back(
          {first_estimates(
               t, b.imu_from_prev.get(),
               {{&a, a.q0}, {&a, a.p0}, {&a, a.sb0}, {&b, b.q0}, {&b, b.p0}, {&b, b.sb0}},
               {BlockKind::quaternion, BlockKind::euclidean, BlockKind::euclidean,
                BlockKind::quaternion, BlockKind::euclidean, BlockKind::euclidean}),
           nullptr,
           {quat(a.q), vec(a.p, 3), vec(a.sb, 9), quat(b.q), vec(b.p, 3), vec(b.sb, 9)}});
    }
    for (auto& [id, f] : features) {
      if (f.anchor_seq < 0) continue;
      if (only_seq >= 0 && f.anchor_seq != only_seq) continue;
      Keyframe* a = find(f.anchor_seq);
      if (a == nullptr) continue;
      for (auto& k : kfs) {
        if (k->seq <= f.anchor_seq || k->seq < f.min_seq) continue;
        const auto o = k->obs.find(id);
        if (o == k->obs.end()) continue;
        t.owned.emplace_back(
            make_bearing_cost(f.anchor_bearing, o->second, T_body_cam, options.bearing_sigma_rad));
        const ceres::CostFunction* cost = first_estimates(
            t, t.owned.back().get(),
            {{a, a->q0}, {a, a->p0}, {k.get(), k->q0}, {k.get(), k->p0}, {nullptr, nullptr}},
            {BlockKind::quaternion, BlockKind::euclidean, BlockKind::quaternion,
             BlockKind::euclidean, BlockKind::euclidean});
        t.list.push_back(
            {cost, &huber, {quat(a->q), vec(a->p, 3), quat(k->q), vec(k->p, 3), vec(&f.rho, 1)}});
        t.bearing_obs.emplace_back(id, k.get());
        t.bearing_index.push_back(t.list.size() - 1);
      }
    }
    return t;
  }

  WindowSolveStats solve() {
    WindowSolveStats st;
    const Stopwatch watch;
    double cpu = thread_cpu_seconds();
    // CPU time since the last mark [ms], and a new mark.
    const auto lap = [&cpu] {
      const double now = thread_cpu_seconds();
      const double ms = (now - cpu) * 1e3;
      cpu = now;
      return ms;
    };
    Terms terms = collect(-1);
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    for (auto& r : terms.list) {
      std::vector<double*> ptrs;
      for (const auto& b : r.blocks) ptrs.push_back(b.data);
      problem.AddResidualBlock(const_cast<ceres::CostFunction*>(r.cost),
                               const_cast<ceres::LossFunction*>(r.loss), ptrs);
    }
    for (auto& k : kfs) {
      if (problem.HasParameterBlock(k->q)) problem.SetManifold(k->q, &manifold);
    }
    if (!options.marginalisation_prior && marginalised > 0) {
      // Pose only: a fixed velocity would carry the scale on.
      for (double* b : {kfs.front()->q, kfs.front()->p}) {
        if (problem.HasParameterBlock(b)) problem.SetParameterBlockConstant(b);
      }
    }
    for (auto& [id, f] : features) {
      if (f.anchor_seq >= 0 && problem.HasParameterBlock(&f.rho)) {
        problem.SetParameterLowerBound(&f.rho, 0, 1e-4);
        ++st.features;
      }
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_SCHUR;
    so.max_num_iterations = options.iterations;
    so.initial_trust_region_radius = options.initial_trust_region;
    so.num_threads = 1;
    so.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    st.cpu.build_ms = lap();
    ceres::Solve(so, &problem, &summary);
    st.cpu.ceres_ms = lap();
    st.cpu.linear_solver_ms = summary.linear_solver_time_in_seconds * 1e3;
    st.cpu.residual_eval_ms = summary.residual_evaluation_time_in_seconds * 1e3;
    st.cpu.jacobian_eval_ms = summary.jacobian_evaluation_time_in_seconds * 1e3;
    st.iterations = static_cast<int>(summary.iterations.size());
    st.converged = summary.termination_type == ceres::CONVERGENCE;
    st.prior_rank = prior_rank;
    st.initial_cost = summary.initial_cost;
    st.final_cost = summary.final_cost;
    st.residuals = static_cast<int>(terms.list.size());
    // Observations far off after the solve are outliers (a wrong LK match):
    // dropped so they neither pull the next solve nor enter a prior.
    const double limit = options.outlier_sigmas * options.bearing_sigma_rad;
    for (std::size_t i = 0; i < terms.bearing_obs.size(); ++i) {
      const auto& [id, k] = terms.bearing_obs[i];
      const Feature& f = features[id];
      Keyframe* a = find(f.anchor_seq);
      const Eigen::Vector2d e =
          bearing_error(f.anchor_bearing, k->obs[id], T_body_cam, a->pose(), k->pose(), f.rho);
      if (e.norm() > limit) {
        k->obs.erase(id);
        ++st.dropped;
      }
    }
    st.cpu.outliers_ms = lap();
    st.solve_ms = watch.elapsed_ms();
    st.keyframes = static_cast<int>(kfs.size());
    return st;
  }

  // WindowOptions::hand_over_anchors (off by default: on the rendered street
  // the window swung with it). Features anchored in `old` that the newest
  // keyframe still sees (their track goes on) move their anchor to the first
  // later keyframe that saw them, at the depth the window
  // estimates now, and keep their later observations; only the old anchor's
  // own view is dropped (not marginalised: the depth stays a state, and a
  // prior on depths would join them all). Marginalising the depth instead
  // and starting the feature again keeps that view but cuts every link
  // between the feature's observations before the marginalisation and after
  // it (KeyframeWindowMarginalisation: 0.9 sigma off the full window after
  // one keyframe, 0.01 sigma when those links are left out of both).
  void hand_over_anchors(const Keyframe& old) {
    const Keyframe& newest = *kfs.back();
    for (auto& [id, f] : features) {
      if (f.anchor_seq != old.seq) continue;
      // A track the newest keyframe lost never comes back: marginalised
      // whole, it keeps all its information.
      if (newest.obs.count(id) == 0) continue;
      const Eigen::Vector3d X = world_point(f);
      for (std::size_t k = 1; k < kfs.size(); ++k) {
        if (kfs[k]->seq < f.min_seq) continue;
        const auto o = kfs[k]->obs.find(id);
        if (o == kfs[k]->obs.end()) continue;
        const double rho = rho_from(*kfs[k], X);
        if (!(rho > 0) || !std::isfinite(rho)) break;
        f.anchor_seq = f.min_seq = kfs[k]->seq;
        f.anchor_bearing = o->second;
        f.rho = rho;
        break;
      }
    }
  }

  void marginalise_oldest(WindowSolveStats& st) {
    const Stopwatch watch;
    const double cpu = thread_cpu_seconds();
    Keyframe& old = *kfs.front();
    st.marginalised = std::make_pair(old.t, old.get());
    // Every keyframe left is in the prior from now on: linearised here, so
    // its residuals' Jacobians stay here (first-estimate Jacobians).
    for (auto& k : kfs) k->freeze_first_estimate();
    if (options.hand_over_anchors) hand_over_anchors(old);
    Terms terms = collect(old.seq);
    std::vector<double*> remove = {old.q, old.p, old.sb};
    std::vector<std::int32_t> anchored;
    for (auto& [id, f] : features) {
      if (f.anchor_seq == old.seq) {
        remove.push_back(&f.rho);
        anchored.push_back(id);
      }
    }
    LinearPrior prior;
    if (options.marginalisation_prior) prior = marginalise(terms.list, remove);
    // The priors that touched the old keyframe are inside the new one.
    std::vector<std::unique_ptr<LinearPriorCost>> rest;
    for (auto& p : priors) {
      bool touches = false;
      for (const auto& b : p->prior().blocks) {
        touches |= b.data == old.q || b.data == old.p || b.data == old.sb;
      }
      if (!touches) rest.push_back(std::move(p));
    }
    priors = std::move(rest);
    // A prior of rank 0 (nothing learnt about the kept states) is no residual.
    prior_rank = static_cast<int>(prior.J.rows());
    if (!prior.blocks.empty() && prior.J.rows() > 0) {
      priors.push_back(std::make_unique<LinearPriorCost>(std::move(prior)));
    }
    const std::int64_t newest = kfs.back()->seq;
    for (const auto id : anchored) {
      Feature& f = features[id];
      f.point_world = world_point(f);
      f.anchor_seq = -1;
      f.min_seq = newest + 1;
      if (!options.reanchor_on_used_observations) continue;
      // VINS-Mono's depth shift: anchor at the next keyframe that saw it and
      // keep its observations (they are also in the prior: counted twice).
      for (std::size_t k = 1; k < kfs.size(); ++k) {
        const auto o = kfs[k]->obs.find(id);
        if (o == kfs[k]->obs.end()) continue;
        const double rho = rho_from(*kfs[k], f.point_world);
        if (!(rho > 0) || !std::isfinite(rho)) break;
        f.anchor_seq = f.min_seq = kfs[k]->seq;
        f.anchor_bearing = o->second;
        f.rho = rho;
        break;
      }
    }
    kfs.pop_front();
    kfs.front()->imu_from_prev.reset();
    ++marginalised;
    // Features no keyframe in the window sees any more are forgotten.
    for (auto it = features.begin(); it != features.end();) {
      bool seen = false;
      for (const auto& k : kfs) seen |= k->obs.count(it->first) > 0;
      it = seen ? std::next(it) : features.erase(it);
    }
    st.marginalise_ms = watch.elapsed_ms();
    st.cpu.marginalise_ms = (thread_cpu_seconds() - cpu) * 1e3;
  }
};

KeyframeWindow::KeyframeWindow(const Eigen::Isometry3d& T_body_cam, const Eigen::Vector3d& gravity,
                               const WindowOptions& options)
    : impl_(std::make_unique<Impl>(T_body_cam, gravity, options)) {
  require_valid(options.validate());
}

KeyframeWindow::~KeyframeWindow() = default;

WindowSolveStats KeyframeWindow::add(double t, const NavState& guess,
                                     const std::vector<KeyframeObservation>& observations,
                                     std::span<const ImuSample> imu, bool solve) {
  Impl& w = *impl_;
  auto k = std::make_unique<Keyframe>();
  k->seq = w.next_seq++;
  k->t = t;
  k->set(guess);
  for (const auto& o : observations) k->obs[o.track_id] = o.bearing.normalized();
  if (!w.kfs.empty()) {
    const Keyframe& prev = *w.kfs.back();
    APLOOP_CHECK(t > prev.t, "KeyframeWindow::add: keyframes must be in time order");
    const NavState ps = prev.get();
    const auto pre = ImuPreintegration::between(imu, prev.t, t, ps.bg, ps.ba, w.options.noise);
    k->imu_from_prev = std::make_unique<ImuFactor>(pre, w.gravity);
  }
  const bool first = w.kfs.empty() && w.marginalised == 0;
  w.kfs.push_back(std::move(k));
  Keyframe& added = *w.kfs.back();
  if (first) w.add_priors_for_first(added);
  w.anchor_waiting(added, observations);
  WindowSolveStats st;
  if (solve && w.kfs.size() >= 2) st = w.solve();
  if (w.kfs.size() > static_cast<std::size_t>(w.options.size)) w.marginalise_oldest(st);
  st.keyframes = static_cast<int>(w.kfs.size());
  return st;
}

WindowSolveStats KeyframeWindow::solve() {
  if (impl_->kfs.size() < 2) return {};
  return impl_->solve();
}

Eigen::MatrixXd KeyframeWindow::information() {
  Impl& w = *impl_;
  const Impl::Terms terms = w.collect(-1);
  std::vector<double*> remove, order;
  for (auto& [id, f] : w.features) {
    if (f.anchor_seq >= 0) remove.push_back(&f.rho);
  }
  for (auto& k : w.kfs) {
    order.push_back(k->q);
    order.push_back(k->p);
    order.push_back(k->sb);
  }
  const ReducedSystem red = reduce(terms.list, remove, 1e-12, order);
  APLOOP_CHECK(red.kept.size() == order.size(),
               "KeyframeWindow::information: a keyframe state no residual touches");
  return red.H;
}

bool KeyframeWindow::empty() const { return impl_->kfs.empty(); }
std::size_t KeyframeWindow::size() const { return impl_->kfs.size(); }
NavState KeyframeWindow::latest() const { return impl_->kfs.back()->get(); }
double KeyframeWindow::latest_t() const { return impl_->kfs.back()->t; }
NavState KeyframeWindow::state(std::size_t k) const { return impl_->kfs.at(k)->get(); }
double KeyframeWindow::stamp(std::size_t k) const { return impl_->kfs.at(k)->t; }
std::size_t KeyframeWindow::marginalised() const { return impl_->marginalised; }

}  // namespace aploop::vo
