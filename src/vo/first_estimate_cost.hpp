#pragma once
// Private to the vo module (Ceres). First-estimate Jacobians for the keyframe
// window (issue 14; Huang, Mourikis, Roumeliotis, "A First-Estimates Jacobian
// EKF for Improving SLAM Consistency", 2008; Dong-Si, Mourikis, "Consistency
// Analysis for Sliding-Window Visual Odometry", ICRA 2012). A state that is
// in the marginalisation prior is linearised there once and for all (the
// prior's Jacobian never changes); if its other residuals are linearised
// wherever the solver goes, their null space no longer matches the prior's
// and the window gains information it does not have. Along the visual scale
// (every position and depth moved together, which only the accelerometer
// observes) that spurious information is what a street at constant speed
// cannot outweigh. This wrapper evaluates the residual at the current values
// and the Jacobians at each block's first estimate (the value it had when it
// entered the prior), so every residual on a state uses the same point.
// WindowOptions::first_estimate_jacobians, off by default: it needs first
// estimates close to the final ones, and EVO's keyframes still move metres
// after their first solve (docs/vo.md, "The keyframe window").

#include <ceres/ceres.h>

#include <vector>

#include "marginalisation.hpp"

namespace aploop::vo {

class FirstEstimateCost : public ceres::CostFunction {
 public:
  /// `inner` is borrowed. `first[k]`: the first estimate (ambient) of
  /// parameter block k, or null to take its Jacobian at the current value.
  FirstEstimateCost(const ceres::CostFunction* inner, std::vector<BlockKind> kinds,
                    std::vector<const double*> first);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const ceres::CostFunction* inner_;
  std::vector<BlockKind> kinds_;
  std::vector<const double*> first_;
};

}  // namespace aploop::vo
