#include "aploop/exec/physics_world.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "aploop/core/error.hpp"
#include "aploop/exec/inverse_kinematics.hpp"
#include "test_bodies.hpp"

namespace aploop::exec {
namespace {

using testing::table;  // top at z = 0

PhysicsBody cube(const std::string& name, const Eigen::Vector3d& p, double half = 0.025) {
  PhysicsBody b;
  b.name = name;
  b.mass = 0.2;
  b.shapes = {{ShapeKind::box, Eigen::Vector3d::Constant(half), Eigen::Isometry3d::Identity()}};
  b.T_world_body.translation() = p;
  return b;
}

bool has_contact(const std::vector<ContactPair>& contacts, const std::string& a,
                 const std::string& b) {
  for (const auto& c : contacts) {
    if ((c.a == a && c.b == b) || (c.a == b && c.b == a)) return true;
  }
  return false;
}

// Tool pointing down (z_tool = −z_world) at p.
Eigen::Isometry3d down_at(const Eigen::Vector3d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = p;
  T.linear() = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return T;
}

// Moves the servo targets linearly in joint space over `seconds`.
void move_to(PhysicsWorld& world, const Eigen::VectorXd& q_goal, double seconds) {
  const Eigen::VectorXd q0 = world.arm_q();
  constexpr double kDt = 0.01;
  const int n = static_cast<int>(seconds / kDt);
  for (int i = 1; i <= n; ++i) {
    world.set_arm_target(q0 + (q_goal - q0) * (static_cast<double>(i) / n));
    world.step(kDt);
  }
  world.step(1.0);  // settle: the steady state is what is checked
}

Eigen::VectorXd ik(const PhysicsWorld& world, const Eigen::Isometry3d& T_world_tool) {
  const IkResult r = solve_ik(world.arm(), T_world_tool, world.arm_q());
  EXPECT_TRUE(r.ok()) << to_string(r.status) << " position error " << r.position_error;
  return r.q;
}

TEST(PhysicsWorld, CubeRestsOnTheTableAndTouchesOnlyIt) {
  PhysicsWorld world({table(), cube("cube", {0.6, 0.3, 0.025})});
  world.step(1.0);
  const Eigen::Vector3d p = world.pose("cube").translation();
  EXPECT_NEAR(p.z(), 0.025, 2e-3);
  EXPECT_NEAR(p.x(), 0.6, 1e-3);
  const auto contacts = world.contacts();
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_TRUE(has_contact(contacts, "cube", "table"));
}

TEST(PhysicsWorld, StackedCubesTouchPairwise) {
  PhysicsWorld world({table(), cube("lower", {0.6, 0.3, 0.025}), cube("upper", {0.6, 0.3, 0.075})});
  world.step(1.0);
  const auto contacts = world.contacts();
  EXPECT_TRUE(has_contact(contacts, "lower", "table"));
  EXPECT_TRUE(has_contact(contacts, "upper", "lower"));
  EXPECT_FALSE(has_contact(contacts, "upper", "table"));
  EXPECT_NEAR(world.pose("upper").translation().z(), 0.075, 3e-3);
}

TEST(PhysicsWorld, ServoedArmReachesItsInverseKinematicsTarget) {
  PhysicsWorld world({table()});
  const Eigen::Isometry3d target = down_at({0.5, -0.2, 0.3});
  move_to(world, ik(world, target), 1.5);
  const Eigen::Isometry3d reached = world.hand_pose();
  // Gravity is compensated, so the servos settle on the commanded joints.
  EXPECT_LT((reached.translation() - target.translation()).norm(), 5e-3);
  EXPECT_GT(reached.linear().col(2).dot(-Eigen::Vector3d::UnitZ()), std::cos(0.02));
}

TEST(PhysicsWorld, FrictionGraspLiftsACube) {
  PhysicsWorld world({table(), cube("cube", {0.55, 0.0, 0.025})});
  world.step(0.2);
  move_to(world, ik(world, down_at({0.55, 0.0, 0.15})), 1.5);   // above
  move_to(world, ik(world, down_at({0.55, 0.0, 0.012})), 1.0);  // around the cube
  world.set_gripper(0.0);
  world.step(0.5);
  EXPECT_TRUE(has_contact(world.contacts(), "cube", "hand"));
  EXPECT_GT(world.gripper_opening(), 0.02);                    // stopped by the cube, not shut
  move_to(world, ik(world, down_at({0.55, 0.0, 0.15})), 1.5);  // lift
  const Eigen::Vector3d p = world.pose("cube").translation();
  EXPECT_GT(p.z(), 0.12);
  const auto contacts = world.contacts();
  EXPECT_TRUE(has_contact(contacts, "cube", "hand"));
  EXPECT_FALSE(has_contact(contacts, "cube", "table"));
  // Released, it falls back onto the table.
  world.set_gripper(0.05);
  world.step(1.0);
  EXPECT_TRUE(has_contact(world.contacts(), "cube", "table"));
  EXPECT_FALSE(has_contact(world.contacts(), "cube", "hand"));
}

TEST(PhysicsWorld, RejectsBadBodiesAndOptions) {
  EXPECT_THROW(PhysicsWorld({cube("hand", {0, 0, 0})}), Error);
  EXPECT_THROW(PhysicsWorld({cube("a", {0, 0, 0}), cube("a", {1, 0, 0})}), Error);
  auto zero = cube("z", {0, 0, 0});
  zero.shapes[0].size.y() = 0.0;
  EXPECT_THROW(PhysicsWorld({zero}), Error);
  PhysicsOptions o;
  o.timestep = 0.1;
  EXPECT_THROW(PhysicsWorld({table()}, o), Error);
  PhysicsWorld world({table()});
  EXPECT_THROW((void)world.pose("nothing"), Error);
}

}  // namespace
}  // namespace aploop::exec
