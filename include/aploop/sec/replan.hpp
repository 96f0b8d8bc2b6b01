#pragma once
// Re-planning in the execution loop (spec sec.md "Execution loop"): when the
// touching relations observed after an action differ from the plan's
// prediction, plan again from the observed scene; when no plan exists, say so
// (the caller escalates to the human).

#include <string>
#include <vector>

#include "aploop/sec/task.hpp"

namespace aploop::sec {

/// Differences between a predicted and an observed scene, matched by object
/// name: "'cucumber piece': predicted present, not observed",
/// "'knife'-'holder': predicted T, observed N", "'knife': predicted on 'holder', observed on
/// 'table'".
std::vector<std::string> compare_scenes(const Scene& predicted, const Scene& observed);

struct ReplanResult {
  bool deviated = false;  ///< The observation differs from the prediction.
  std::vector<std::string> differences;
  TaskResult plan;  ///< The new plan from the observed scene (if deviated).
};

/// Compares, and when the scenes differ plans `targets` again from `observed`.
ReplanResult replan(const Planner& planner, const Scene& predicted, const Scene& observed,
                    const std::vector<Target>& targets, const RuleSet* rules,
                    const PlannerOptions& options, const std::string& source);

}  // namespace aploop::sec
