#include "aploop/exec/observe_cloud.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "aploop/core/data_dir.hpp"
#include "aploop/exec/executor.hpp"
#include "aploop/exec/primitives.hpp"
#include "aploop/exec/world_builder.hpp"
#include "aploop/sec/ontology.hpp"
#include "aploop/sec/replan.hpp"
#include "aploop/sec/scene_json.hpp"
#include "aploop/sim/tabletop_catalog.hpp"
#include "test_bodies.hpp"

namespace aploop::exec {
namespace {

// The relations both modes must agree on: every pair's T/N and every
// object's support, by name.
void expect_same_sem(const sec::Scene& contacts, const sec::Scene& cloud) {
  EXPECT_TRUE(sec::compare_scenes(contacts, cloud).empty())
      << "contacts:\n"
      << sem_text(contacts) << "cloud:\n"
      << sem_text(cloud) << [&] {
           std::string d;
           for (const auto& s : sec::compare_scenes(contacts, cloud)) d += s + "\n";
           return d;
         }();
}

// Lets the world settle, then looks with the contacts and the camera: the
// camera's SEM must be the contact list's.
Observation settle_and_compare(PhysicsWorld& world, const sec::Scene& ref, CloudObserver& camera) {
  world.step(0.5);
  const Observation contacts = observe_contacts(world, ref);
  EXPECT_TRUE(contacts.at_rest());
  Observation cloud = camera.observe(world, ref);
  expect_same_sem(contacts.scene, cloud.scene);
  return cloud;
}

// The world the builder made from a tabletop file comes back as the same
// primitives at the same places: the mapping is the builder's, reversed.
TEST(CloudObserve, TabletopStateIsTheWorldTheBuilderStartedFrom) {
  const sim::TabletopWorld tabletop = sim::load_tabletop_world("scenario2");
  const PhysicsWorld world(physics_bodies(tabletop), physics_options(tabletop));
  const TabletopState st = tabletop_state(world, reference_scene(tabletop), false);
  EXPECT_TRUE(st.T_tabletop_world.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_TRUE(st.world.table.size.head<2>().isApprox(tabletop.table.size.head<2>()));
  ASSERT_EQ(st.world.objects.size(), tabletop.objects.size());
  for (std::size_t i = 0; i < tabletop.objects.size(); ++i) {
    const auto& want = tabletop.objects[i];
    const auto& got = st.world.objects[i];
    EXPECT_EQ(got.name, want.name);
    EXPECT_EQ(got.kind, want.kind);
    const auto a = want.world_parts(), b = got.world_parts();
    ASSERT_EQ(a.size(), b.size()) << want.name;
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].type, b[k].type) << want.name;
      EXPECT_LT((a[k].T_parent_part.translation() - b[k].T_parent_part.translation()).norm(), 1e-9)
          << want.name << " part " << k;
      EXPECT_LT((a[k].size - b[k].size).norm() + std::abs(a[k].radius - b[k].radius) +
                    std::abs(a[k].length - b[k].length),
                1e-12)
          << want.name << " part " << k;
    }
    EXPECT_EQ(st.label_names[i + 2], want.name);
  }
}

// The sauce in its bottle is seen as the bottle (it is hidden inside it),
// so the scene's content stays hidden at the start.
TEST(CloudObserve, ASauceInItsBottleIsSeenAsTheBottle) {
  const sim::TabletopWorld tabletop = sim::load_tabletop_world("scenario3");
  PhysicsWorld world(physics_bodies(tabletop), physics_options(tabletop));
  world.step(0.3);
  const sec::Scene reference = sec::load_scene(data_dir() / "scenarios" / "scenario3.json");
  const TabletopState st = tabletop_state(world, reference, false);
  int particles = 0;
  for (std::size_t i = 0; i < st.world.objects.size(); ++i) {
    if (st.world.objects[i].name.rfind("sauce#", 0) != 0) continue;
    ++particles;
    EXPECT_EQ(st.label_names[i + 2], "bottle");
  }
  EXPECT_GT(particles, 0);
  const Observation o = CloudObserver().observe(world, reference);
  const auto sauce = o.scene.find("sauce");
  ASSERT_TRUE(sauce.has_value());
  EXPECT_FALSE(o.scene.present(*sauce));
  EXPECT_EQ(o.scene.content(*o.scene.find("bottle")), static_cast<int>(*sauce));
  expect_same_sem(observe_contacts(world, reference).scene, o.scene);
}

const char* kOneCube = R"({"format": "aploop.scene/1", "objects": [
    {"id": 0, "name": "table", "kinds": ["support"]},
    {"id": 1, "name": "a", "on": "table"}],
  "sem": ["0 T", "T 1"]})";

// One object on a table, picked and placed elsewhere: the camera's SEM is
// the contact list's, and the object is seen where it now stands.
TEST(CloudObserve, OneObjectAfterPickAndPlaceTouchesAsInContactsMode) {
  PhysicsWorld world(
      {testing::table(), testing::box_body("a", {0.025, 0.025, 0.025}, {0.5, -0.15, 0.025})});
  world.step(0.2);
  const sec::Scene ref = sec::parse_scene(kOneCube, "test");
  const PrimitiveResult r = pick_and_place(world, "a", {0.55, 0.12, 0.0});
  ASSERT_TRUE(r.ok()) << to_string(r.status) << ": " << r.message;
  CloudObserver camera;
  const Observation cloud = settle_and_compare(world, ref, camera);
  EXPECT_TRUE(cloud.scene.present(1));
  EXPECT_TRUE(cloud.scene.touching(0, 1));
  EXPECT_EQ(cloud.scene.support(1), 0);
  EXPECT_EQ(camera.stats().looks, 1);
}

// Two cubes, one put on the other: the stack's touching and support as the
// contacts see them; and with the hand held over the stack, the hand is
// filtered out (no object the reference does not know) while it hides the
// cubes' tops.
TEST(CloudObserve, StackedCubesAsInContactsModeAndTheHandIsNoObject) {
  PhysicsWorld world({testing::table(),
                      testing::box_body("a", {0.025, 0.025, 0.025}, {0.5, -0.15, 0.025}),
                      testing::box_body("b", {0.04, 0.04, 0.03}, {0.55, 0.15, 0.03})});
  world.step(0.2);
  const sec::Scene ref = sec::parse_scene(R"({"format": "aploop.scene/1", "objects": [
      {"id": 0, "name": "table", "kinds": ["support"]},
      {"id": 1, "name": "a", "on": "table"}, {"id": 2, "name": "b", "on": "table"}],
    "sem": ["0 T T", "T 1 N", "T N 2"]})",
                                          "test");
  const Eigen::Vector3d b_top = world.pose("b").translation() + Eigen::Vector3d(0, 0, 0.03);
  const PrimitiveResult r = pick_and_place(world, "a", b_top);
  ASSERT_TRUE(r.ok()) << to_string(r.status) << ": " << r.message;
  CloudObserver camera;
  const Observation cloud = settle_and_compare(world, ref, camera);
  EXPECT_EQ(cloud.scene.support(1), 2);
  EXPECT_EQ(cloud.scene.size(), ref.size());
  // The robot is drawn: its label exists, perception never names it.
  const TabletopState st = tabletop_state(world, ref, true);
  EXPECT_EQ(st.world.objects.back().name, "robot");
  EXPECT_TRUE(st.label_names.back().empty());
  EXPECT_TRUE(st.masked.back());
  EXPECT_FALSE(st.masked[2]);
}

// Scenario 1 carried out with the camera in the loop instead of the contact
// list: the apple is pushed to the pedestal and the final view confirms it.
TEST(CloudObserve, Scenario1InCloudModeSucceeds) {
  const sim::TabletopWorld tabletop = sim::load_tabletop_world("scenario1");
  const sec::Scene reference = sec::load_scene(data_dir() / "scenarios" / "scenario1.json");
  PhysicsWorld world(physics_bodies(tabletop), physics_options(tabletop));
  const sec::Planner planner(sec::Ontology::builtin());
  ExecuteOptions options;
  auto camera = std::make_shared<CloudObserver>();
  options.observer = cloud_observer(camera);
  options.clear_view = true;
  const ExecutionResult r =
      execute(world, planner, reference, {{"push together", "red apple", "", "pedestal"}}, nullptr,
              options);
  for (const auto& s : r.steps)
    for (const auto& d : s.differences) std::printf("  %s: %s\n", s.action.c_str(), d.c_str());
  ASSERT_TRUE(r.achieved()) << r.reason;
  EXPECT_TRUE(r.truth_agrees);
  const sec::Scene& s = r.final_scene;
  EXPECT_TRUE(s.touching(*s.find("red apple"), *s.find("pedestal")));
  EXPECT_GE(camera->stats().looks, 4);  // start, after the push, the confirmation
  std::printf("  %d looks, %.0f ms render + %.0f ms perception per look\n", camera->stats().looks,
              1e3 * camera->stats().render_seconds / camera->stats().looks,
              1e3 * camera->stats().perceive_seconds / camera->stats().looks);
}

}  // namespace
}  // namespace aploop::exec
