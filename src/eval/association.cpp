#include "aploop/eval/association.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace aploop::eval {

std::vector<std::pair<std::size_t, std::size_t>> associate(const Trajectory& gt,
                                                           const Trajectory& est,
                                                           double max_difference, double offset) {
  // Candidates: for each estimate stamp, the two ground-truth neighbours in
  // time; then greedy by smallest difference, each pose used once (TUM).
  std::vector<std::tuple<double, std::size_t, std::size_t>> candidates;
  for (std::size_t j = 0; j < est.size(); ++j) {
    const double t = est.stamps[j] + offset;
    const auto it = std::lower_bound(gt.stamps.begin(), gt.stamps.end(), t);
    const std::size_t hi = static_cast<std::size_t>(it - gt.stamps.begin());
    for (std::size_t i : {hi == 0 ? hi : hi - 1, hi}) {
      if (i >= gt.size()) continue;
      const double diff = std::abs(gt.stamps[i] - t);
      if (diff <= max_difference) candidates.emplace_back(diff, i, j);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> gt_used(gt.size(), false), est_used(est.size(), false);
  std::vector<std::pair<std::size_t, std::size_t>> matches;
  for (const auto& [diff, i, j] : candidates) {
    if (gt_used[i] || est_used[j]) continue;
    gt_used[i] = est_used[j] = true;
    matches.emplace_back(i, j);
  }
  std::sort(matches.begin(), matches.end(),
            [](const auto& a, const auto& b) { return a.second < b.second; });
  return matches;
}

}  // namespace aploop::eval
