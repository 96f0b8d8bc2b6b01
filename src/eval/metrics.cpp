#include "aploop/eval/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "aploop/core/error.hpp"
#include "aploop/core/stats.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/eval/association.hpp"

namespace aploop::eval {

std::string EvalOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.non_negative("max_time_difference", max_time_difference);
  v.finite("time_offset", time_offset);
  for (std::size_t i = 0; i < rpe_fractions.size(); ++i) {
    const double f = rpe_fractions[i];
    v.check(f > 0.0 && f <= 1.0, "rpe_fractions[" + std::to_string(i) + "]", f, "in (0, 1]");
  }
  return v.message();
}

namespace {
double rotation_angle_deg(const Eigen::Matrix3d& R) {
  const double c = std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * 180.0 / std::numbers::pi;
}
}  // namespace

EvalResult evaluate(const Trajectory& gt, const Trajectory& est, const EvalOptions& options) {
  require_valid(options.validate());
  EvalResult r;
  r.alignment = options.alignment;
  const auto matches = associate(gt, est, options.max_time_difference, options.time_offset);
  r.matched = matches.size();
  if (matches.size() < 3) {
    r.status = EvalStatus::too_few_matches;
    r.message = "only " + std::to_string(matches.size()) + " poses matched in time (tolerance " +
                std::to_string(options.max_time_difference) +
                " s); check the time stamps and --max-dt";
    return r;
  }
  Points src, dst;
  std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>> G, E;
  for (const auto& [i, j] : matches) {
    G.push_back(gt.poses[i]);
    E.push_back(est.poses[j]);
    dst.push_back(gt.poses[i].translation());
    src.push_back(est.poses[j].translation());
    r.stamps.push_back(gt.stamps[i]);
  }
  r.transform = align(src, dst, options.alignment);
  r.scale = r.transform.scale;
  // Scale error of a Sim(3) fit, reported whatever the alignment.
  try {
    r.scale_error_percent = std::abs(1.0 - align(src, dst, Alignment::sim3).scale) * 100.0;
  } catch (const Error&) {
    r.scale_error_percent = 0.0;
  }
  // ATE (Sturm 2012): position errors after alignment.
  double sum2 = 0, sum = 0, dist = 0;
  for (std::size_t k = 0; k < src.size(); ++k) {
    const Eigen::Vector3d p = r.transform.apply(src[k]);
    const double e = (p - dst[k]).norm();
    if (k > 0) dist += (dst[k] - dst[k - 1]).norm();
    r.est_positions.push_back(p);
    r.gt_positions.push_back(dst[k]);
    r.error_m.push_back(e);
    r.distance_m.push_back(dist);
    sum2 += e * e;
    sum += e;
    r.ate_max_m = std::max(r.ate_max_m, e);
  }
  const double n = static_cast<double>(src.size());
  r.ate_rmse_m = std::sqrt(sum2 / n);
  r.ate_mean_m = sum / n;
  r.ate_median_m = median(r.error_m);
  r.path_length_m = dist;
  r.final_displacement_global_m = r.error_m.back();
  // Final displacement: estimate aligned at its first pose (scale from the
  // global alignment when it has one), so the end-point distance is the
  // error accumulated since the start (the thesis's cumulative error).
  {
    Similarity start;
    start.scale = r.scale;
    start.rotation = G.front().linear() * E.front().linear().transpose();
    start.translation =
        G.front().translation() - start.scale * start.rotation * E.front().translation();
    r.final_displacement_m = (start.apply(src.back()) - dst.back()).norm();
  }
  r.drift_percent = r.path_length_m > 0 ? 100.0 * r.final_displacement_m / r.path_length_m : 0.0;
  // RPE over distance segments (KITTI style): for every start pose, the first
  // pose at least `length` further along the ground truth.
  for (double fraction : options.rpe_fractions) {
    RpeSegment seg;
    seg.length_m = fraction * r.path_length_m;
    if (seg.length_m <= 0) continue;
    double t2 = 0, pct = 0, rot = 0;
    std::size_t j = 0;
    for (std::size_t i = 0; i < G.size(); ++i) {
      j = std::max(j, i + 1);
      while (j < G.size() && r.distance_m[j] - r.distance_m[i] < seg.length_m) ++j;
      if (j >= G.size()) break;
      const Eigen::Isometry3d Ai = r.transform.apply(E[i]), Aj = r.transform.apply(E[j]);
      const Eigen::Isometry3d dG = G[i].inverse() * G[j];
      const Eigen::Isometry3d dA = Ai.inverse() * Aj;
      const Eigen::Isometry3d err = dG.inverse() * dA;
      const double te = err.translation().norm();
      t2 += te * te;
      // Percent of the segment actually travelled (>= length_m by sampling).
      pct += 100.0 * te / (r.distance_m[j] - r.distance_m[i]);
      rot += rotation_angle_deg(err.linear());
      ++seg.count;
    }
    if (seg.count == 0) continue;
    const double c = static_cast<double>(seg.count);
    seg.trans_rmse_m = std::sqrt(t2 / c);
    seg.trans_mean_percent = pct / c;
    seg.rot_mean_deg = rot / c;
    r.rpe.push_back(seg);
  }
  r.message = "matched " + std::to_string(r.matched) + " of " + std::to_string(est.size()) +
              " estimate poses";
  return r;
}

}  // namespace aploop::eval
