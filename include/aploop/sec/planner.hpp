#pragma once
// The SEC planner (spec sec.md "Planning"): from a scene and a target action
// with its objects, find the action sequences that make the target's
// preconditions hold, simulating each action with its effect definition.
//
// The thesis describes a search tree: the root is the current scene; every
// afforded, structure-changing action is a child; a branch ends when its
// preconditions hold (a solution: the branch + the target), when its chain
// repeats a scene (a loop) or at the maximum length. Solutions are ranked by
// the number of actions, then the total SEC length, then the object ids.
//
// Two searches implement exactly that ranking:
//  - best (default): A* over hashed scenes with the lexicographic cost
//    (actions, SEC length, step keys) and an admissible lower bound (every
//    object stacked on an object whose tower the target forbids must be moved
//    once, breaking all its contacts; lower_bound() gives the details). Duplicate scenes keep only
//    their best prefix, which is sound because two prefixes reaching the same scene compare like
//    the full plans built from them. The first plan popped is the top-ranked one of the tree.
//  - all: the thesis's tree itself, depth-first with loop detection along the
//    branch and the same bound to cut branches that cannot finish within the
//    maximum length; every solution is collected and ranked.
// Tests check that both agree and that no shorter plan exists (exhaustive
// breadth-first search on small random scenes).

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/sec/binding.hpp"
#include "aploop/sec/ontology.hpp"
#include "aploop/sec/scene.hpp"

namespace aploop::sec {

/// The target: an action and its objects (indices into the start scene).
struct Goal {
  const ActionDef* action = nullptr;
  Binding binding;
};

/// Resolves a target given by names; throws aploop::Error naming `source`, the
/// object and the problem (unknown, absent, missing or superfluous role).
Goal make_goal(const Scene& scene, const Ontology& ontology, const std::string& action,
               const std::string& main, const std::string& primary, const std::string& secondary,
               const std::string& source);

struct PlannerOptions {
  int max_length = 6;           ///< Most actions in a plan, the target included; >= 1.
  bool all = false;             ///< Enumerate every solution of the tree instead of the best one.
  std::size_t max_plans = 100;  ///< all: keep at most this many plans (best first); >= 1.
  std::size_t max_expansions = 200'000;  ///< Search budget (expanded scenes); >= 1.
  bool use_bound = true;  ///< Use the admissible bound (off: plain uniform-cost / full tree).
  /// "" when valid, else "<owner>.<field> = <value>: must be <constraint>".
  [[nodiscard]] std::string validate(std::string_view owner = "planner") const;
};

struct PlanStep {
  const ActionDef* action = nullptr;
  Binding binding;                       ///< Indices into the scene the step starts from.
  std::string main, primary, secondary;  ///< Object names ("" if the role is unused).
  int main_id = -1, primary_id = -1, secondary_id = -1;
  int sec_length = 0;
};

struct Plan {
  std::vector<PlanStep> steps;  ///< The target is the last step.
  int sec_length = 0;           ///< Sum over the steps.
  std::vector<Scene> scenes;    ///< scenes[k]: before step k; scenes.back(): the predicted end.
  [[nodiscard]] std::size_t actions() const { return steps.size(); }
};

/// Ranking of the spec: fewer actions, then shorter total SEC, then lower
/// object ids step by step (main, secondary, primary), then action number.
bool ranks_before(const Plan& a, const Plan& b);

enum class PlanStatus { kSolved, kUnsolvable, kLimit };
const char* to_string(PlanStatus s);

struct PlanResult {
  PlanStatus status = PlanStatus::kUnsolvable;
  std::string message;
  std::vector<Plan> plans;    ///< Best first.
  std::size_t solutions = 0;  ///< Solutions found (all: may exceed plans.size()).
  std::size_t expanded = 0;   ///< Scenes expanded.
  std::size_t generated = 0;  ///< Successor scenes generated.
  double seconds = 0.0;
};

class Planner {
 public:
  explicit Planner(const Ontology& ontology);

  /// Plans from `start` (validated first) towards `goal`. Throws Error for
  /// invalid options or a goal that does not fit the scene; an unsolvable goal
  /// is a normal result.
  [[nodiscard]] PlanResult plan(const Scene& start, const Goal& goal,
                                const PlannerOptions& options = {}) const;

  /// One afforded structure-changing action and the scene it leads to.
  struct Successor {
    std::size_t action = 0;  ///< Index into ontology().actions().
    Binding binding;
    Scene scene;
    int sec_length = 0;
  };
  /// Every afforded structure-changing action of `s`, in a fixed order.
  [[nodiscard]] std::vector<Successor> successors(const Scene& s) const;
  /// Do the target's preconditions (layers 0–2) hold in `s`?
  [[nodiscard]] bool goal_holds(const Scene& s, const Goal& g) const;
  /// Admissible lower bound on (actions, SEC length) still needed from `s`,
  /// the target included.
  void lower_bound(const Scene& s, const Goal& g, int& actions, int& sec) const;

  [[nodiscard]] const Ontology& ontology() const { return *ontology_; }

  /// Rebuilds a full plan (names, SEC lengths, predicted scenes) from steps.
  [[nodiscard]] Plan build_plan(const Scene& start,
                                const std::vector<std::pair<std::size_t, Binding>>& steps) const;

 private:
  PlanResult best(const Scene& start, const Goal& goal, const PlannerOptions& o) const;
  PlanResult all(const Scene& start, const Goal& goal, const PlannerOptions& o) const;

  const Ontology* ontology_;
  std::vector<std::size_t> expandable_;  ///< Actions with changes_structure.
};

/// Replays `plan` from `start`: "" if every step is afforded when it runs, the
/// predicted scenes match the simulation and the last step is the target;
/// otherwise the first problem found.
std::string check_plan(const Scene& start, const Goal& goal, const Plan& plan);

}  // namespace aploop::sec
