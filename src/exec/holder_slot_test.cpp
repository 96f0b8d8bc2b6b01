#include "aploop/exec/holder_slot.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <numbers>

#include "aploop/core/error.hpp"
#include "aploop/exec/observe.hpp"
#include "aploop/exec/primitives.hpp"
#include "aploop/exec/world_builder.hpp"
#include "aploop/sim/tabletop_catalog.hpp"

namespace aploop::exec {
namespace {

const PhysicsBody& body_of(const std::vector<PhysicsBody>& bodies, const std::string& name) {
  for (const auto& b : bodies)
    if (b.name == name) return b;
  throw Error("no body " + name);
}

// Scenario 4's holder: walls 6 mm apart, end stops 3 cm apart, its floor
// 8 cm below the top, at z = 0.02 in the world.
TEST(HolderSlot, TheScenario4HolderHasItsKnifeSlot) {
  const auto bodies = physics_bodies(sim::load_tabletop_world("scenario4"));
  const PhysicsBody& holder = body_of(bodies, "holder");
  const auto slot = find_slot(holder, holder.T_world_body);
  ASSERT_TRUE(slot.has_value());
  EXPECT_NEAR(slot->half_long, 0.015, 1e-3);
  EXPECT_NEAR(slot->half_narrow, 0.003, 1e-3);
  EXPECT_NEAR(slot->depth, 0.08, 1e-3);
  EXPECT_NEAR(slot->T_world_slot.translation().z(), 0.02, 1e-3);
  EXPECT_NEAR((slot->T_world_slot.translation() - Eigen::Vector3d(0, 0.22, 0.02)).norm(), 0, 1e-3);
  // The knife's blade (2.5 cm × 2 mm) fits, its handle does not; a box has
  // no slot at all.
  const Shape* blade = blade_for(body_of(bodies, "knife"), *slot);
  ASSERT_NE(blade, nullptr);
  EXPECT_NEAR(blade->size.minCoeff(), 0.001, 1e-6);
  EXPECT_FALSE(find_slot(body_of(bodies, "cutting board"), Eigen::Isometry3d::Identity()));
}

// The error routine's primitive: a knife lying flat on the table (dropped)
// is taken by its handle from above, turned blade-down and put into the
// slot, where it ends standing on the slot's floor, resting on the holder.
TEST(HolderSlot, KnifeLyingOnTheTableIsPutIntoItsHolder) {
  const sim::TabletopWorld w = sim::load_tabletop_world("scenario4");
  std::vector<PhysicsBody> bodies = physics_bodies(w);
  for (auto& b : bodies) {
    if (b.name != "knife") continue;
    // Flat on the table (its 1.6 cm thin side up), between the board and
    // the holder, the handle toward the arm.
    b.T_world_body = Eigen::Isometry3d::Identity();
    b.T_world_body.linear() =
        Eigen::AngleAxisd(-0.5 * std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
    b.T_world_body.translation() = Eigen::Vector3d(-0.12, 0.08, 0.0081);
  }
  PhysicsWorld world(bodies, physics_options(w));
  world.step(0.3);
  ASSERT_LT(world.pose("knife").translation().z(), 0.02);
  const PrimitiveResult r = insert_into_holder(world, "knife", "holder");
  ASSERT_TRUE(r.ok()) << to_string(r.status) << ": " << r.message;
  world.step(0.5);
  const auto slot = holder_slot(world, "holder");
  ASSERT_TRUE(slot.has_value());
  // The blade's tip (knife frame (0, 0, -0.1)) on the slot's floor, inside it.
  const Eigen::Vector3d tip =
      slot->T_world_slot.inverse() * (world.pose("knife") * Eigen::Vector3d(0, 0, -0.1));
  EXPECT_LT(std::abs(tip.x()), slot->half_long);
  EXPECT_LT(std::abs(tip.y()), slot->half_narrow);
  EXPECT_LT(tip.z(), 0.003);
  const Observation o = observe_contacts(world, reference_scene(w));
  const auto knife = o.scene.find("knife");
  const auto holder = o.scene.find("holder");
  ASSERT_TRUE(knife && holder);
  EXPECT_EQ(o.scene.support(*knife), static_cast<int>(*holder));
}

}  // namespace
}  // namespace aploop::exec
