#include "aploop/exec/recovery.hpp"

#include <gtest/gtest.h>

#include "test_bodies.hpp"

namespace aploop::exec {
namespace {

using testing::box_body;
using testing::table;

PhysicsBody small_cube(const std::string& name, const Eigen::Vector3d& p) {
  return box_body(name, {0.025, 0.025, 0.025}, p, false, 0.15);
}

TEST(Recovery, ObjectsOnTheTableWithinReachLeaveARecovery) {
  PhysicsWorld world(
      {table(), small_cube("a", {0.5, -0.15, 0.025}), small_cube("b", {0.55, 0.15, 0.025})});
  world.step(0.2);
  EXPECT_EQ(no_recovery_reason(world, "table", {"a", "b"}), "");
  // A name the world does not have yet (a piece not cut) is no obstacle.
  EXPECT_EQ(no_recovery_reason(world, "table", {"a", "a piece"}), "");
}

TEST(Recovery, ObjectOffTheTableOrOutOfReachLeavesNone) {
  // "low" lies beside the table, below its top; "far" on its far corner,
  // where ObjectOutOfReachIsReportedNotMoved finds no joint solution.
  PhysicsWorld world({table(), box_body("floor", {2.0, 2.0, 0.05}, {0.0, 0.0, -0.6}, true),
                      small_cube("low", {1.2, 0.0, -0.525}), small_cube("far", {0.95, 0.55, 0.025}),
                      small_cube("near", {0.5, 0.0, 0.025})});
  world.step(0.2);
  EXPECT_EQ(no_recovery_reason(world, "table", {"near", "low"}), "'low' is off the table");
  EXPECT_EQ(no_recovery_reason(world, "table", {"far", "near"}), "'far' is out of the arm's reach");
  // Only what the task needs counts.
  EXPECT_EQ(no_recovery_reason(world, "table", {"near"}), "");
}

}  // namespace
}  // namespace aploop::exec
