#include "aploop/fleet/sim3_ransac.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "aploop/core/validate.hpp"

namespace aploop::fleet {

std::string Sim3RansacOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.at_least("iterations", iterations, 1)
      .positive("chi", chi)
      .non_negative("sigma_floor", sigma_floor)
      .at_least("min_inliers", min_inliers, 3)
      .in_range("min_inlier_ratio", min_inlier_ratio, 0.0, 1.0)
      .in_range("min_sample_spread", min_sample_spread, 0.0, 1.0)
      .non_negative("refits", refits);
  return v.message();
}

namespace {

Sim3 fit(const std::vector<PointPair>& pairs, const std::vector<int>& idx) {
  Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(idx.size()));
  Eigen::Matrix3Xd dst(3, static_cast<Eigen::Index>(idx.size()));
  for (std::size_t k = 0; k < idx.size(); ++k) {
    src.col(static_cast<Eigen::Index>(k)) = pairs[static_cast<std::size_t>(idx[k])].b;
    dst.col(static_cast<Eigen::Index>(k)) = pairs[static_cast<std::size_t>(idx[k])].a;
  }
  return Sim3::from_matrix(Eigen::umeyama(src, dst, true));
}

// Smallest triangle height over its longest side: 0 for collinear points.
double spread(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r) {
  const double longest = std::max({(q - p).norm(), (r - q).norm(), (p - r).norm()});
  if (longest <= 0) return 0;
  const double area2 = (q - p).cross(r - p).norm();
  return area2 / (longest * longest);
}

struct Classification {
  std::vector<int> inliers;
  double cost = 0;  // truncated squared error (MSAC), lower is better
};

Classification classify(const std::vector<PointPair>& pairs, const Sim3& T, double floor2,
                        double chi) {
  Classification c;
  const double chi2 = chi * chi;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const PointPair& p = pairs[i];
    const double var = p.sigma_a * p.sigma_a + T.scale * T.scale * p.sigma_b * p.sigma_b + floor2;
    const double e2 = (p.a - T * p.b).squaredNorm() / var;
    if (e2 < chi2) {
      c.inliers.push_back(static_cast<int>(i));
      c.cost += e2;
    } else {
      c.cost += chi2;
    }
  }
  return c;
}

}  // namespace

Sim3RansacResult estimate_sim3(const std::vector<PointPair>& pairs,
                               const Sim3RansacOptions& options) {
  require_valid(options.validate());
  Sim3RansacResult out;
  const int n = static_cast<int>(pairs.size());
  if (n < std::max(3, options.min_inliers)) {
    out.message = std::to_string(n) + " pairs, fewer than min_inliers";
    return out;
  }
  // The noise floor scales with the scene: a fraction of the median depth of
  // the A points (their distance from A's origin is not the depth, so use
  // the spread around their centroid, which is what the fit is sensitive to).
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const PointPair& p : pairs) centroid += p.a;
  centroid /= n;
  std::vector<double> dist;
  dist.reserve(pairs.size());
  for (const PointPair& p : pairs) dist.push_back((p.a - centroid).norm());
  std::nth_element(dist.begin(), dist.begin() + n / 2, dist.end());
  const double floor = options.sigma_floor * dist[static_cast<std::size_t>(n / 2)];
  const double floor2 = floor * floor;

  std::mt19937 rng(options.seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  Classification best;
  best.cost = std::numeric_limits<double>::infinity();
  Sim3 best_T;
  for (int it = 0; it < options.iterations; ++it) {
    const int i = pick(rng);
    int j = pick(rng), k = pick(rng);
    if (i == j || j == k || i == k) continue;
    ++out.samples;
    const auto& P = pairs;
    const auto si = static_cast<std::size_t>(i), sj = static_cast<std::size_t>(j),
               sk = static_cast<std::size_t>(k);
    if (spread(P[si].a, P[sj].a, P[sk].a) < options.min_sample_spread ||
        spread(P[si].b, P[sj].b, P[sk].b) < options.min_sample_spread) {
      ++out.degenerate_samples;
      continue;
    }
    const Sim3 T = fit(pairs, {i, j, k});
    if (!T.finite()) {
      ++out.degenerate_samples;
      continue;
    }
    Classification c = classify(pairs, T, floor2, options.chi);
    if (c.cost < best.cost) {
      best = std::move(c);
      best_T = T;
    }
  }
  if (best.inliers.size() < 3) {
    out.message = "no minimal sample with 3 inliers";
    return out;
  }
  // Refit on all inliers, re-classify: the minimal sample's noise shrinks.
  for (int r = 0; r < options.refits; ++r) {
    const Sim3 T = fit(pairs, best.inliers);
    if (!T.finite()) break;
    Classification c = classify(pairs, T, floor2, options.chi);
    if (c.inliers.size() < 3) break;
    best_T = T;
    const bool same = c.inliers == best.inliers;
    best = std::move(c);
    if (same) break;
  }
  out.T_a_b = best_T;
  out.inliers = best.inliers;
  out.inlier_ratio = static_cast<double>(best.inliers.size()) / n;
  double sum = 0;
  for (int i : best.inliers)
    sum += (pairs[static_cast<std::size_t>(i)].a - best_T * pairs[static_cast<std::size_t>(i)].b)
               .squaredNorm();
  out.rms = std::sqrt(sum / static_cast<double>(best.inliers.size()));
  if (static_cast<int>(best.inliers.size()) < options.min_inliers) {
    out.message = std::to_string(best.inliers.size()) + " inliers, fewer than min_inliers";
    return out;
  }
  if (out.inlier_ratio < options.min_inlier_ratio) {
    out.message = "inlier ratio " + std::to_string(out.inlier_ratio) + " below min_inlier_ratio";
    return out;
  }
  out.success = true;
  out.message = "ok";
  return out;
}

}  // namespace aploop::fleet
