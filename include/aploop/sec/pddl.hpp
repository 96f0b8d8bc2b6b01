#pragma once
// PDDL export of one SEC planning problem (domain, problem, and our best plan
// in the IPC plan format), for cross-checking with classical planners and
// plan validators (docs/sec.md "PDDL export").
//
// The domain is compiled from the effect definitions. Costs use the
// :action-costs requirement: an action costs kPddlActionWeight plus its SEC
// length, so minimising total cost minimises the number of actions first and
// the total SEC length second — our ranking up to the final tie-break by
// object ids, which a cost cannot express. A SEC length depends on how many
// contacts the lifted object has; each action that lifts therefore comes in
// variants <name>-k (k = contacts broken) whose precondition pins the exact
// contact set. Cut pieces are pre-declared spare objects. The plan length
// limit has no PDDL counterpart (the optimum is the shortest plan anyway).
// Not exported: actions that make an object vanish (pipette) — their SEC
// length depends on the load's contacts too; a plan using one is reported.

#include <filesystem>
#include <string>
#include <vector>

#include "aploop/core/output.hpp"
#include "aploop/sec/ontology.hpp"
#include "aploop/sec/planner.hpp"

namespace aploop::sec {

inline constexpr int kPddlActionWeight = 1000;

struct PddlTexts {
  std::string domain, problem;
  std::string plan;  ///< Our best plan in the IPC format; empty if none.
  std::string note;  ///< Why the plan could not be written, if so.
};

/// Builds domain, problem and (if `best` is given) plan texts.
PddlTexts to_pddl(const Scene& scene, const Goal& goal, const Ontology& ontology, const Plan* best);

/// Stages <dir>/domain.pddl, problem.pddl and (if any) plan.txt into `files`,
/// which the caller commits together with its other outputs; `dir` must
/// exist. Returns the target paths.
std::vector<std::string> stage_pddl(const std::filesystem::path& dir, const PddlTexts& texts,
                                    StagedFiles& files);

/// Writes <dir>/domain.pddl, problem.pddl and plan.txt, all or none (a
/// folder it had to create is removed again on failure); returns the paths.
std::vector<std::string> write_pddl(const std::filesystem::path& dir, const Scene& scene,
                                    const Goal& goal, const Ontology& ontology, const Plan* best);

/// A PDDL-safe name: lower case, [a-z0-9_-], starting with a letter.
std::string pddl_name(const std::string& s);

}  // namespace aploop::sec
