#pragma once
// The closed action–perception loop (spec sec.md, "Execution loop"):
// observe the scene, plan, carry out the plan's next action with a movement
// primitive, observe again and compare with what the plan predicted. On a
// mismatch — or a primitive that failed — plan again from what was observed;
// when no plan exists, escalate with the observed scene and the reason. The
// loop reports success only when the final observation matches the plan's
// predicted end scene, which includes the target's postcondition.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/exec/faults.hpp"
#include "aploop/exec/observe.hpp"
#include "aploop/exec/physics_world.hpp"
#include "aploop/exec/primitives.hpp"
#include "aploop/sec/planner.hpp"
#include "aploop/sec/rules.hpp"
#include "aploop/sec/scene.hpp"

namespace aploop::exec {

struct ExecuteOptions {
  PrimitiveOptions primitive;
  ObserveOptions observe;
  sec::PlannerOptions planner;
  int max_replans = 4;        ///< re-plans before escalating
  double settle_time = 0.5;   ///< after a primitive, before observing [s]
  double rest_timeout = 2.0;  ///< longest wait for the scene to come to rest [s]
  /// Before a look, the loop waits (up to rest_timeout) until no object moves
  /// faster than this [m/s]: an apple still rolling away from where it was
  /// pushed touched its neighbour in the look but not seconds later.
  double still_speed = 0.002;
  FaultRates faults;       ///< injected faults (none by default)
  std::uint64_t seed = 1;  ///< of the faults
  double free_spot_clearance =
      0.06;  ///< around a spot an object is set down on: the open fingers reach that far [m]
  double drop_height = 0.03;  ///< drop: the object's bottom above the target's top at release [m]
  /// What the loop sees: observe_contacts() with `observe` when empty; a
  /// CloudObserver for the `cloud` mode (observe_cloud.hpp). The final check
  /// of the simulator's truth (ExecutionResult::truth_agrees) always uses
  /// the contacts.
  std::function<Observation(const PhysicsWorld& world, const sec::Scene& reference)> observer;
  /// After each action, the arm stands up out of the camera's view before
  /// the loop looks (stand_up()): a camera across the table cannot see
  /// through the arm. For the cloud mode; the contacts do not need it.
  bool clear_view = false;
  std::string validate(std::string_view owner = "execute") const;
};

enum class ExecStatus { achieved, escalated };

/// One executed action: what was planned, done, predicted and observed.
struct ExecStep {
  int replan = 0;  ///< which plan (0 = the first) it belonged to
  std::string action, main, primary, secondary;
  PrimitiveResult primitive;
  std::string predicted_sem;             ///< the SEM rows the plan predicted after it
  std::string observed_sem;              ///< the SEM rows observed after it
  std::vector<std::string> differences;  ///< predicted vs observed (sec::compare_scenes)
  std::vector<std::string> faults;       ///< injected during this step
  bool second_look = false;              ///< a deviation was looked at again
  double t_start = 0.0, t_end = 0.0;     ///< simulated time [s]
};

struct ExecutionResult {
  ExecStatus status = ExecStatus::escalated;
  std::string reason;  ///< why escalated ("" when achieved)
  std::vector<ExecStep> steps;
  int replans = 0;
  double sim_time = 0.0;   ///< [s]
  double wall_time = 0.0;  ///< [s]
  sec::Scene final_scene;  ///< the last observation
  /// The simulator's own contacts, without injected faults, agree with the
  /// final observation: false on an achieved run is a silent failure (the
  /// loop believed something untrue), which the benchmark counts.
  bool truth_agrees = true;
  /// The last pour's content fraction inside its target (negative: no pour).
  double poured_fraction = -1.0;
  /// The faults that struck during the run, per kind.
  FaultCounts struck;
  [[nodiscard]] bool achieved() const { return status == ExecStatus::achieved; }
};

/// Carries out `targets` (as `aploop plan` takes them) in `world`, starting
/// from the observed scene, with `reference` giving the objects' ids and
/// kinds (the scenario's scene file). `on_step` sees every step as it ends.
ExecutionResult execute(PhysicsWorld& world, const sec::Planner& planner,
                        const sec::Scene& reference, const std::vector<sec::Target>& targets,
                        const sec::RuleSet* rules, const ExecuteOptions& options = {},
                        const std::function<void(const ExecStep&)>& on_step = {});

/// The SEM rows of a scene, one line per object ("T 1 N").
std::string sem_text(const sec::Scene& scene);

std::string_view to_string(ExecStatus status);

}  // namespace aploop::exec
