#include "aploop/exec/primitives.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <numbers>
#include <optional>

#include "aploop/core/error.hpp"
#include "aploop/exec/holder_slot.hpp"
#include "aploop/exec/observe.hpp"
#include "aploop/exec/world_builder.hpp"
#include "aploop/sec/scene_json.hpp"
#include "aploop/sim/tabletop_catalog.hpp"
#include "test_bodies.hpp"

namespace aploop::exec {
namespace {

// Cubes of 0.15 kg.
PhysicsBody light_box(const std::string& name, const Eigen::Vector3d& half,
                      const Eigen::Vector3d& p) {
  return testing::box_body(name, half, p, false, 0.15);
}
using testing::table;

const char* kTwoCubes = R"({"format": "aploop.scene/1", "objects": [
    {"id": 0, "name": "table", "kinds": ["support"]},
    {"id": 1, "name": "a", "on": "table"}, {"id": 2, "name": "b", "on": "table"}],
  "sem": ["0 T T", "T 1 N", "T N 2"]})";

std::vector<PhysicsBody> two_cubes() {
  return {table(), light_box("a", {0.025, 0.025, 0.025}, {0.5, -0.15, 0.025}),
          light_box("b", {0.04, 0.04, 0.03}, {0.55, 0.15, 0.03})};
}

TEST(Primitives, PickAndPlacePutsOneCubeOnTheOther) {
  PhysicsWorld world(two_cubes());
  world.step(0.2);
  const sec::Scene ref = sec::parse_scene(kTwoCubes, "test");
  const Eigen::Vector3d b_top = world.pose("b").translation() + Eigen::Vector3d(0, 0, 0.03);
  const PrimitiveResult r = pick_and_place(world, "a", b_top);
  ASSERT_TRUE(r.ok()) << to_string(r.status) << ": " << r.message;
  world.step(0.5);
  const Observation o = observe_contacts(world, ref);
  ASSERT_TRUE(o.at_rest());
  EXPECT_TRUE(o.scene.touching(1, 2));
  EXPECT_FALSE(o.scene.touching(1, 0));
  EXPECT_EQ(o.scene.support(1), 2);
  EXPECT_TRUE(o.held.empty());
  EXPECT_LT((world.pose("a").translation().head<2>() - b_top.head<2>()).norm(), 0.01);
  EXPECT_GT(r.duration, 1.0);
}

// An open tray: a base and four walls, 0.16 m square outside, 0.05 m tall.
PhysicsBody tray(const std::string& name, const Eigen::Vector3d& p) {
  PhysicsBody b = testing::box_body(name, {0.08, 0.08, 0.004}, p, false, 0.3);
  b.shapes.front().T_body_shape.translation() = Eigen::Vector3d(0, 0, -0.021);
  for (int k = 0; k < 4; ++k) {
    const bool along_x = k < 2;
    const double sign = k % 2 == 0 ? 1.0 : -1.0;
    Shape wall{ShapeKind::box,
               along_x ? Eigen::Vector3d(0.08, 0.004, 0.025) : Eigen::Vector3d(0.004, 0.08, 0.025),
               Eigen::Isometry3d::Identity()};
    wall.T_body_shape.translation() =
        along_x ? Eigen::Vector3d(0, sign * 0.076, 0) : Eigen::Vector3d(sign * 0.076, 0, 0);
    b.shapes.push_back(wall);
  }
  return b;
}

TEST(Primitives, DropLetsTheCubeFallIntoTheTray) {
  PhysicsWorld world({table(), light_box("a", {0.025, 0.025, 0.025}, {0.5, -0.15, 0.025}),
                      tray("tray", {0.55, 0.15, 0.025})});
  world.step(0.3);
  const sec::Scene ref = sec::parse_scene(R"({"format": "aploop.scene/1", "objects": [
      {"id": 0, "name": "table", "kinds": ["support"]},
      {"id": 1, "name": "a", "on": "table"}, {"id": 2, "name": "tray", "on": "table"}],
    "sem": ["0 T T", "T 1 N", "T N 2"]})",
                                          "test");
  const Eigen::Vector3d rim = world.pose("tray").translation() + Eigen::Vector3d(0, 0, 0.025);
  const PrimitiveResult r = drop(world, "a", rim, 0.03);
  ASSERT_TRUE(r.ok()) << to_string(r.status) << ": " << r.message;
  world.step(0.5);
  const Observation o = observe_contacts(world, ref);
  ASSERT_TRUE(o.at_rest());
  EXPECT_TRUE(o.scene.touching(1, 2));
  EXPECT_FALSE(o.scene.touching(1, 0));
  EXPECT_EQ(o.scene.support(1), 2);
  EXPECT_TRUE(o.held.empty());
  // It fell: at release its bottom was above the rim, now it lies on the base.
  EXPECT_LT(world.pose("a").translation().z(), rim.z());
}

TEST(Primitives, PushTogetherMakesTheCubesTouch) {
  PhysicsWorld world(two_cubes());
  world.step(0.2);
  const sec::Scene ref = sec::parse_scene(kTwoCubes, "test");
  const Eigen::Vector3d pa = world.pose("a").translation();
  const Eigen::Vector3d pb = world.pose("b").translation();
  Eigen::Vector3d d = pb - pa;
  d.z() = 0.0;
  const PrimitiveResult r = push(world, "a", d.normalized(), d.norm(), {}, "b");
  ASSERT_TRUE(r.ok()) << to_string(r.status) << ": " << r.message;
  world.step(0.5);
  const Observation o = observe_contacts(world, ref);
  EXPECT_TRUE(o.scene.touching(1, 2)) << "a at " << world.pose("a").translation().transpose()
                                      << ", b at " << world.pose("b").translation().transpose();
  EXPECT_TRUE(o.scene.touching(1, 0));
  EXPECT_EQ(o.scene.support(1), 0);
  // b was not shoved away: the push stopped at the contact.
  EXPECT_LT((world.pose("b").translation() - pb).norm(), 0.01);
}

// A first push rolls an apple, and its body frame turns with it. The box
// around its body-frame extent, turned, is up to sqrt(3) times its radius
// across: the re-planned push of scenario 1 (seeds 1, 6, 10) opened the fork
// wider than the apple, which passed between the fingers untouched.
TEST(Primitives, PushTogetherMovesARolledAppleIntoTheCube) {
  PhysicsBody apple;
  apple.name = "apple";
  apple.mass = 0.2;
  apple.shapes = {{ShapeKind::sphere, {0.04, 0.0, 0.0}, Eigen::Isometry3d::Identity()}};
  apple.T_world_body.linear() = Eigen::Quaterniond::FromTwoVectors(
                                    Eigen::Vector3d(1, 1, 1).normalized(), Eigen::Vector3d::UnitX())
                                    .toRotationMatrix();
  apple.T_world_body.translation() = Eigen::Vector3d(0.5, -0.15, 0.04);
  PhysicsWorld world({table(), apple, light_box("b", {0.04, 0.04, 0.03}, {0.55, 0.15, 0.03})});
  world.step(0.2);
  const Eigen::Vector3d pa = world.pose("apple").translation();
  Eigen::Vector3d d = world.pose("b").translation() - pa;
  d.z() = 0.0;
  const PrimitiveResult r = push(world, "apple", d.normalized(), d.norm() - 0.06, {}, "b");
  ASSERT_TRUE(r.ok()) << to_string(r.status) << ": " << r.message;
  EXPECT_GT((world.pose("apple").translation() - pa).norm(), 0.1);
}

TEST(Primitives, PushThatCannotReachIsAMissedContact) {
  PhysicsWorld world(two_cubes());
  world.step(0.2);
  const PrimitiveResult r = push(world, "a", {0.0, 1.0, 0.0}, 0.05, {}, "b");
  EXPECT_EQ(r.status, PrimitiveStatus::missed_contact) << r.message;
}

TEST(Primitives, ObjectOutOfReachIsReportedNotMoved) {
  PhysicsWorld world({table(), light_box("far", {0.025, 0.025, 0.025}, {0.95, 0.55, 0.025})});
  world.step(0.2);
  const PrimitiveResult r = pick_and_place(world, "far", {0.5, 0.0, 0.0});
  EXPECT_EQ(r.status, PrimitiveStatus::unreachable) << r.message;
  EXPECT_NE(r.message.find("far"), std::string::npos);
}

// A cucumber-like capsule (r 2.2 cm, 16 cm long plus its caps) whose long
// axis is its body z, as the tabletop worlds build a lying cucumber.
PhysicsBody lying_capsule(const std::string& name, const Eigen::Vector3d& p,
                          const Eigen::Matrix3d& R) {
  PhysicsBody b;
  b.name = name;
  b.mass = 0.25;
  b.shapes = {{ShapeKind::capsule, {0.022, 0.08, 0.0}, Eigen::Isometry3d::Identity()}};
  b.T_world_body.linear() = R;
  b.T_world_body.translation() = p;
  return b;
}

TEST(Primitives, PushMovesALyingCapsuleAcrossTheTable) {
  // Its body-frame extent is 10 cm tall: the fork went down to where that
  // box's bottom would be, into the table.
  const Eigen::Matrix3d along_x =
      Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  PhysicsWorld world({table(), lying_capsule("cucumber", {0.5, -0.1, 0.022}, along_x)});
  world.step(0.3);
  const Eigen::Vector3d p0 = world.pose("cucumber").translation();
  EXPECT_EQ(push_blocked_by(world, "cucumber", {0.0, 1.0, 0.0}), "");  // only the table below
  const PrimitiveResult r = push(world, "cucumber", {0.0, 1.0, 0.0}, 0.05);
  ASSERT_TRUE(r.ok()) << to_string(r.status) << ": " << r.message;
  world.step(0.5);
  EXPECT_GT(world.pose("cucumber").translation().y() - p0.y(), 0.03);
  EXPECT_LT(world.pose("cucumber").translation().z(), 0.03);  // still lying on the table
}

// The cucumber slipped from the fingers over the board and came to rest
// with one end on the table and its middle on the board's edge, 11° up
// (scenario 4, slip seed 3).
std::vector<PhysicsBody> cucumber_on_the_board_edge() {
  const double tilt = 11.0 * std::numbers::pi / 180.0;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(-(std::numbers::pi / 2 - tilt), Eigen::Vector3d::UnitX())
          .toRotationMatrix();
  return {table(), testing::box_body("board", {0.1, 0.1, 0.01}, {0.5, 0.1, 0.01}, false, 0.4),
          lying_capsule("cucumber", {0.5, -0.0265, 0.0375}, R)};
}

TEST(Primitives, CucumberOnTheBoardEdgeIsPickedNotPushed) {
  PhysicsWorld world(cucumber_on_the_board_edge());
  world.step(0.5);
  ASSERT_GT(world.pose("cucumber").translation().z(), 0.03) << "it should lean on the board";
  // Pushed off the board (away from it, -y), the fork would come down on it.
  EXPECT_EQ(push_blocked_by(world, "cucumber", {0.0, -1.0, 0.0}), "board");
  // Picked from above at its true height, the fingertips clear the table
  // (they went 9 mm too low and touched it).
  const PrimitiveResult r = pick_and_place(world, "cucumber", {0.5, -0.25, 0.0});
  ASSERT_TRUE(r.ok()) << to_string(r.status) << ": " << r.message;
  world.step(0.5);
  const auto contacts = world.contacts();
  const bool on_board = std::any_of(contacts.begin(), contacts.end(), [](const ContactPair& c) {
    return (c.a == "cucumber" && c.b == "board") || (c.a == "board" && c.b == "cucumber");
  });
  EXPECT_FALSE(on_board);
  EXPECT_LT(world.pose("cucumber").translation().z(), 0.03);  // lying on the table
}

TEST(Primitives, RejectsUnknownAndFixedObjects) {
  PhysicsWorld world(two_cubes());
  EXPECT_THROW((void)pick_and_place(world, "nothing", {0.5, 0, 0}), Error);
  EXPECT_THROW((void)pick_and_place(world, "table", {0.5, 0, 0}), Error);
  EXPECT_THROW((void)push(world, "a", {0, 0, 1}, 0.1), Error);
}

}  // namespace
}  // namespace aploop::exec

namespace aploop::exec {
namespace {

// The scenario worlds' bodies, with the object to cut built in halves.
std::vector<PhysicsBody> scenario_bodies(const std::string& name, bool cuttable) {
  const sim::TabletopWorld w = sim::load_tabletop_world(name);
  std::vector<PhysicsBody> bodies = physics_bodies(w);
  if (cuttable) make_cuttable(bodies, "cucumber", "cucumber piece", "knife");
  return bodies;
}

// The cut on the table, where the cucumber lies (the primitive alone; the
// kitchen rule's cutting board is the planner's business).
struct CutRun {
  std::unique_ptr<PhysicsWorld> world;
  PrimitiveResult result;
  Observation observed;
  Eigen::Vector3d knife_start;
};

CutRun run_cut(const PrimitiveOptions& options = {},
               const std::optional<Eigen::Isometry3d>& T_world_cucumber = std::nullopt) {
  const sim::TabletopWorld w = sim::load_tabletop_world("scenario4");
  CutRun run;
  std::vector<PhysicsBody> bodies = scenario_bodies("scenario4", true);
  if (T_world_cucumber) {
    // On the board, where the green apple stood: the apple goes to the
    // cucumber's place on the table, as the kitchen plan moves it.
    for (auto& b : bodies) {
      if (b.name == "cucumber") b.T_world_body = *T_world_cucumber;
      if (b.name == "green apple")
        b.T_world_body.translation() = Eigen::Vector3d(-0.25, -0.1, 0.035);
    }
  }
  run.world = std::make_unique<PhysicsWorld>(std::move(bodies), physics_options(w));
  run.world->step(0.3);
  run.knife_start = run.world->pose("knife").translation();
  run.result = cut(*run.world, "cucumber", "knife", options);
  run.world->step(0.5);
  run.observed = observe_contacts(*run.world, reference_scene(w));
  return run;
}

TEST(Primitives, CutSeparatesTheHalvesIntoThePlannersPiece) {
  const CutRun run = run_cut();
  EXPECT_TRUE(run.result.separated) << run.result.message;
  EXPECT_TRUE(run.world->separated("cucumber"));
  const sec::Scene& scene = run.observed.scene;
  const auto piece = scene.find("cucumber piece");
  const auto cucumber = scene.find("cucumber");
  ASSERT_TRUE(piece.has_value());
  ASSERT_TRUE(cucumber.has_value());
  EXPECT_TRUE(scene.present(*piece));
  // As cut's spawn says: the piece touches main and main's support, on
  // which it rests.
  EXPECT_TRUE(scene.touching(*piece, *cucumber));
  EXPECT_TRUE(scene.touching(*piece, 0));
  EXPECT_EQ(scene.support(*piece), 0);
  EXPECT_EQ(scene.object(*piece).kinds, scene.object(*cucumber).kinds);
  // The knife went back into its holder's slot: its blade's tip (knife
  // frame (0, 0, -0.1)) inside the slot, within 3 mm of its floor, and it
  // rests on the holder (it used to wedge on a wall's top).
  const auto slot = holder_slot(*run.world, "holder");
  ASSERT_TRUE(slot.has_value());
  const Eigen::Vector3d tip =
      slot->T_world_slot.inverse() * (run.world->pose("knife") * Eigen::Vector3d(0, 0, -0.1));
  EXPECT_LT(std::abs(tip.x()), slot->half_long);
  EXPECT_LT(std::abs(tip.y()), slot->half_narrow);
  EXPECT_LT(tip.z(), 0.003);
  EXPECT_TRUE(run.result.ok()) << run.result.message;
  EXPECT_EQ(scene.support(*scene.find("knife")), static_cast<int>(*scene.find("holder")));
}

// Scenario 4, slip seed 3: the cucumber slipped, was pushed off the table's
// spot and set on the board again, 5° turned and rolled 19° about its own
// axis (the pose logged at that run's cut). The turned body-frame box made
// it 3 cm wider across the stroke than its 2 cm radius (none of the cut's
// eight ways reached the stroke's start or the lift out of its end) and
// its bottom 5 mm lower than it is (the board stopped the edge short of it,
// and a full stroke did not split it; push seeds 7 and 20).
TEST(Primitives, CutSplitsACucumberTurnedAndRolledOnTheBoard) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      Eigen::Quaterniond(0.704979, -0.118627, 0.697084, -0.054822).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.04739, -0.09957, 0.04187);
  const CutRun run = run_cut({}, T);
  EXPECT_TRUE(run.result.ok()) << to_string(run.result.status) << ": " << run.result.message;
  EXPECT_TRUE(run.result.stroked);
  EXPECT_TRUE(run.result.separated);
  EXPECT_TRUE(run.world->separated("cucumber"));
}

TEST(Primitives, CutThatMissesLeavesTheObjectWhole) {
  PrimitiveOptions o;
  o.cut_offset = 0.14;  // beyond the cucumber's end (0.102 m from its centre)
  const CutRun run = run_cut(o);
  EXPECT_FALSE(run.result.separated) << run.result.message;
  EXPECT_FALSE(run.world->separated("cucumber"));
  EXPECT_FALSE(run.observed.scene.find("cucumber piece").has_value());
}

TEST(Primitives, CutThatFailsToSeparateLeavesTheObjectWhole) {
  PrimitiveOptions o;
  o.cut_fails = true;
  const CutRun run = run_cut(o);
  EXPECT_FALSE(run.result.separated);
  EXPECT_FALSE(run.world->separated("cucumber"));
  EXPECT_FALSE(run.observed.scene.find("cucumber piece").has_value());
}

// The issue's goal: at least 90 % of the 24 particles end inside the bowl
// (the mapping needs < 10 % elsewhere to see "sauce on bowl" only), with
// the apple still in the bowl.
TEST(Primitives, PourMovesTheParticlesIntoTheBowl) {
  const sim::TabletopWorld w = sim::load_tabletop_world("scenario3");
  PhysicsWorld world(scenario_bodies("scenario3", false), physics_options(w));
  world.step(0.5);
  EXPECT_GT(content_fraction_in(world, "sauce", "bottle"), 0.99);
  EXPECT_EQ(content_fraction_in(world, "sauce", "bowl"), 0.0);
  const PrimitiveResult r = pour(world, "bottle", "bowl");
  EXPECT_TRUE(r.ok()) << to_string(r.status) << ": " << r.message;
  std::printf("pour: %.0f %% of the particles in the bowl\n", 100.0 * r.content_in_target);
  EXPECT_GE(r.content_in_target, 0.9);
  EXPECT_DOUBLE_EQ(r.content_in_target, content_fraction_in(world, "sauce", "bowl"));
}

}  // namespace
}  // namespace aploop::exec
