#pragma once
// The symbolic layer above the SEC planner (spec sec.md "High-level
// knowledge"): expands user targets with the rules into atomic targets and
// plans them one after the other, each from the scene the previous plan
// predicts. The result concatenates the sub-plans.

#include <string>
#include <vector>

#include "aploop/sec/planner.hpp"
#include "aploop/sec/rules.hpp"

namespace aploop::sec {

struct TaskResult {
  PlanStatus status = PlanStatus::kUnsolvable;
  std::string message;
  /// Best first. With several atomic targets the alternatives (options.all)
  /// are those of the last atomic target, each after the best prefix.
  std::vector<Plan> plans;
  std::vector<std::string> notes;  ///< Rules applied, preparations inserted.
  std::vector<Target> atomic;      ///< The atomic targets planned, in order.
  std::size_t solutions = 0;
  std::size_t expanded = 0;
  std::size_t generated = 0;
  double seconds = 0.0;
};

/// Plans `targets` in order from `start`. `rules` may be null (the SEC planner
/// alone). Bad targets (unknown action/object, absent object) throw
/// aploop::Error naming `source`; an unreachable target is a normal result.
TaskResult plan_task(const Planner& planner, const Scene& start, const std::vector<Target>& targets,
                     const RuleSet* rules, const PlannerOptions& options,
                     const std::string& source);

}  // namespace aploop::sec
