#pragma once
// Affordance in three layers (spec sec.md "Affordance"):
//  1. SEC layer: the action's first SEM (its start constraints) holds;
//  2. topology layer: every subgraph around main, and around the second
//     object, has a shape the precondition table allows;
//  3. movement primitives: the hardware-independent steps the action needs,
//     instantiated with object names (and, with ESEC vectors, the approach
//     direction).
// Layer 0 is the plain role check (objects exist, are present, are distinct,
// main is not the global support) done before the three layers.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "aploop/sec/binding.hpp"
#include "aploop/sec/ontology.hpp"
#include "aploop/sec/scene.hpp"
#include "aploop/sec/structure.hpp"

namespace aploop::sec {

struct CheckResult {
  bool ok = true;
  int layer = 0;       ///< The layer that failed (0 roles, 1 SEC, 2 topology); 0 if ok.
  std::string reason;  ///< Why not, naming objects and subgraphs; empty if ok.
};

/// Layers 0–2 for one action on given objects, with a reason on failure.
CheckResult check_action(const Scene& scene, const ActionDef& action, const Binding& b);

/// The same decision without building messages; `main` and `second` are the
/// summarize() results of main and of the second object (nullptr if none),
/// which the planner shares across all candidate actions.
bool action_allowed(const Scene& scene, const ActionDef& action, const Binding& b,
                    const ShapeSummary& main, const ShapeSummary* second);

/// Layer 1 alone: does every start constraint hold?
bool start_holds(const Scene& scene, const ActionDef& action, const Binding& b,
                 std::string* reason = nullptr);

/// Layer 3: the action's primitives with "{role}" replaced by object names.
/// With ESEC vectors around main, "approach" primitives carry the direction
/// opposite to the mean blocked direction (the least obstructed side).
std::vector<std::string> instantiate_primitives(const Scene& scene, const ActionDef& action,
                                                const Binding& b);

/// Direction from which the hand can approach `object`: the normalised
/// negative sum of the ESEC vectors from `object` toward what it touches;
/// +z when there are none or they cancel out.
Eigen::Vector3d approach_direction(const Scene& scene, std::size_t object);

/// One row of the affordance table printed by `aploop afford`.
struct AffordanceRow {
  const ActionDef* action = nullptr;
  enum class Verdict { kAllowed, kNotAllowed, kNeedsKnowledge } verdict = Verdict::kAllowed;
  int layer = 0;                        ///< Failing layer for kNotAllowed.
  std::string reason;                   ///< Why not / which knowledge is needed.
  std::vector<std::string> candidates;  ///< Second objects that work when none was given.
  std::vector<std::string> primitives;  ///< For allowed actions with all roles bound.
};

/// All actions of the ontology for `main` (and the optional primary/secondary):
/// the full pipeline of the spec (load all actions, filter by layer 1, then 2,
/// extract the primitives). An action needing a second object that was not
/// given is tried with every present object and lists those that work.
std::vector<AffordanceRow> afford_all(const Scene& scene, const Ontology& ontology,
                                      std::size_t main, std::optional<std::size_t> primary,
                                      std::optional<std::size_t> secondary);

const char* to_string(AffordanceRow::Verdict v);

}  // namespace aploop::sec
