#pragma once
// Timestamp association of two trajectories as in the TUM benchmark tools
// (Sturm et al. 2012, associate.py): each estimate pose is matched to the
// nearest ground-truth pose within a tolerance, every pose used at most once.

#include <utility>
#include <vector>

#include "aploop/eval/trajectory.hpp"

namespace aploop::eval {

/// Index pairs (ground truth, estimate), in increasing time. `offset` is
/// added to the estimate's stamps before matching.
std::vector<std::pair<std::size_t, std::size_t>> associate(const Trajectory& gt,
                                                           const Trajectory& est,
                                                           double max_difference = 0.02,
                                                           double offset = 0.0);

}  // namespace aploop::eval
