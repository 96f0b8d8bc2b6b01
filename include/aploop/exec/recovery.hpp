#pragma once
// Whether a task that the loop escalated could have been recovered at all
// (issue 11: "100 % correct escalations where none exists"). Judged from the
// simulator's true state, not from what the loop saw: an escalation is
// correct only when an object the task needs is truly off the table or out
// of the arm's reach; otherwise a recovery existed and the escalation is a
// failure of the loop.

#include <string>
#include <vector>

#include "aploop/exec/physics_world.hpp"

namespace aploop::exec {

/// Why no plan can recover a task that needs the bodies `needed` (names not
/// in the world, such as a piece not cut yet, are skipped): the first one
/// that is off the table `table` (its centre below the table's top or
/// outside its footprint) or beyond the arm's reach (no joint solution for
/// the hand pointing down 0.12 m above its top, at any of eight yaws). ""
/// when every needed body is on the table within reach: a recovery exists.
std::string no_recovery_reason(const PhysicsWorld& world, const std::string& table,
                               const std::vector<std::string>& needed);

}  // namespace aploop::exec
