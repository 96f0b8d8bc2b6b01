// Property tests of the planner on seeded random scenes (design.md: fixed
// seeds, bounds not raw values): every plan is valid step by step, the first
// plan is as short as the shortest found by an exhaustive breadth-first
// search written independently here, the A* ranking equals the thesis's full
// tree, and every simulated action ends in a shape its postcondition allows.

#include <gtest/gtest.h>

#include <deque>
#include <random>
#include <unordered_set>

#include "aploop/sec/planner.hpp"
#include "aploop/sec/random_scene.hpp"
#include "aploop/sec/simulate.hpp"
#include "aploop/sec/structure.hpp"

namespace aploop::sec {
namespace {

// Plain BFS over scenes: the fewest actions (target included) that reach a
// scene where the goal holds, or -1 within `max_length`.
int shortest(const Planner& p, const Scene& start, const Goal& g, int max_length) {
  struct Item {
    Scene s;
    int depth;
  };
  std::deque<Item> q{{start, 0}};
  std::vector<Scene> seen{start};
  while (!q.empty()) {
    Item it = std::move(q.front());
    q.pop_front();
    if (p.goal_holds(it.s, g)) return it.depth + 1;
    if (it.depth + 2 > max_length) continue;
    for (auto& c : p.successors(it.s)) {
      bool dup = false;
      for (const auto& v : seen) dup = dup || v.same_state(c.scene);
      if (dup) continue;
      seen.push_back(c.scene);
      q.push_back({std::move(c.scene), it.depth + 1});
    }
  }
  return -1;
}

std::string plan_text(const Plan& p) {
  std::string d;
  for (const auto& s : p.steps) {
    d += s.action->name + "(" + s.main + "," + s.secondary + s.primary + ") ";
  }
  return d;
}

// A random target whose objects exist and are present.
Goal random_goal(const Scene& s, const Ontology& ont, std::mt19937& rng) {
  static const char* kActions[] = {"put on top", "push together", "push apart",  "cut",
                                   "take down",  "pour",          "push on top", "put over"};
  std::vector<std::size_t> movable;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.present(i) && !s.is_global_support(i)) movable.push_back(i);
  }
  for (;;) {
    const auto& a = ont.get(kActions[std::uniform_int_distribution<int>(0, 7)(rng)]);
    Goal g;
    g.action = &a;
    g.binding.main =
        movable[std::uniform_int_distribution<std::size_t>(0, movable.size() - 1)(rng)];
    if (!a.has_primary && !a.has_secondary) return g;
    const auto other = std::uniform_int_distribution<std::size_t>(0, s.size() - 1)(rng);
    if (other == g.binding.main || !s.present(other)) continue;
    (a.has_secondary ? g.binding.secondary : g.binding.primary) = static_cast<int>(other);
    return g;
  }
}

TEST(PlannerProperties, AStarMatchesTreeAndExhaustiveBfsOnSmallScenes) {
  const auto& ont = Ontology::builtin();
  const Planner planner(ont);
  std::mt19937 rng(20260512);
  int solved = 0, multi_step = 0;
  for (std::uint32_t seed = 0; seed < 60; ++seed) {
    TabletopOptions to;
    to.objects = 4 + seed % 3;
    to.stack_probability = 0.5;
    to.contact_probability = 0.3;
    to.content_probability = 0.2;
    const Scene s = random_tabletop(to, seed);
    const Goal g = random_goal(s, ont, rng);
    PlannerOptions o;
    o.max_length = 3;
    const auto best = planner.plan(s, g, o);
    PlannerOptions tree = o;
    tree.all = true;
    tree.use_bound = false;
    tree.max_plans = 100000;
    const auto full = planner.plan(s, g, tree);
    const int bfs = shortest(planner, s, g, o.max_length);
    SCOPED_TRACE("seed " + std::to_string(seed) + ", goal " + g.action->name);
    ASSERT_EQ(best.status == PlanStatus::kSolved, bfs > 0);
    ASSERT_EQ(full.status == PlanStatus::kSolved, bfs > 0);
    if (bfs < 0) continue;
    ++solved;
    multi_step += bfs > 1 ? 1 : 0;
    EXPECT_EQ(static_cast<int>(best.plans[0].actions()), bfs);      // no shorter plan exists
    EXPECT_EQ(plan_text(best.plans[0]), plan_text(full.plans[0]));  // same top-ranked plan
    EXPECT_EQ(best.plans[0].sec_length, full.plans[0].sec_length);
    // The bound only prunes branches that cannot finish: same solution set.
    PlannerOptions bounded = tree;
    bounded.use_bound = true;
    EXPECT_EQ(planner.plan(s, g, bounded).solutions, full.solutions);
    for (std::size_t k = 0; k < full.plans.size(); ++k) {
      ASSERT_EQ(check_plan(s, g, full.plans[k]), "") << plan_text(full.plans[k]);
      if (k > 0) {
        EXPECT_FALSE(ranks_before(full.plans[k], full.plans[k - 1]));
      }
    }
    EXPECT_EQ(check_plan(s, g, best.plans[0]), "");
  }
  // The sample must exercise real planning, not only trivial goals.
  EXPECT_GE(solved, 20);
  EXPECT_GE(multi_step, 5);
}

TEST(PlannerProperties, EffectsEndInShapesThePostconditionsAllow) {
  const auto& ont = Ontology::builtin();
  const Planner planner(ont);
  int checked = 0;
  for (std::uint32_t seed = 100; seed < 140; ++seed) {
    TabletopOptions to;
    to.objects = 6;
    to.stack_probability = 0.4;
    to.contact_probability = 0.3;
    to.content_probability = 0.3;
    const Scene s = random_tabletop(to, seed);
    for (const auto& c : planner.successors(s)) {
      const auto& a = ont.actions()[c.action];
      const auto m = c.binding.main;
      c.scene.validate("after " + a.name);  // invariants kept
      // The outcome around main: shape 1 if it ends alone, else the shapes of
      // the subgraphs the action created (neighbours it did not touch before).
      const auto after = decompose(c.scene, m);
      if (after.size() == 1) {
        EXPECT_EQ(a.post[0], Cell::kAllowed) << a.name << " seed " << seed;
      }
      for (std::size_t k = 1; k < after.size(); ++k) {
        const auto o = static_cast<std::size_t>(after[k].other);
        if (o < s.size() && s.touching(m, o)) continue;
        EXPECT_EQ(a.post[after[k].shape - 1], Cell::kAllowed)
            << a.name << " seed " << seed << " shape " << after[k].shape;
      }
      EXPECT_GE(c.sec_length, 3);  // grasp, release and one relation at least
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(PlannerProperties, TowerProblemsNeedExactlyTheirActions) {
  const Planner planner(Ontology::builtin());
  for (int k = 0; k <= 5; ++k) {
    const auto p = tower_problem(12, k / 2, k - k / 2, 7 + k);
    const Goal g =
        make_goal(p.scene, Ontology::builtin(), "put on top", p.main, "", p.secondary, "t");
    const auto r = planner.plan(p.scene, g, {});
    ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
    EXPECT_EQ(static_cast<int>(r.plans[0].actions()), p.actions);
    EXPECT_LT(r.expanded, 200u) << "k " << k;  // the bound keeps the search narrow
    EXPECT_EQ(check_plan(p.scene, g, r.plans[0]), "");
    // Every tower object went to the table (id 0 ranks first).
    for (std::size_t s = 0; s + 1 < r.plans[0].steps.size(); ++s) {
      EXPECT_EQ(r.plans[0].steps[s].secondary, "table");
    }
  }
}

TEST(PlannerProperties, DegenerateScenes) {
  const auto& ont = Ontology::builtin();
  const Planner planner(ont);
  TabletopOptions one;
  one.objects = 2;  // the table and a single object
  const Scene s = random_tabletop(one, 1);
  Goal g = make_goal(s, ont, "push", "o1", "", "", "single");
  auto r = planner.plan(s, g, {});
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_EQ(r.plans[0].actions(), 1u);
  g = make_goal(s, ont, "push apart", "o1", "table", "", "single");
  r = planner.plan(s, g, {});
  EXPECT_EQ(r.status, PlanStatus::kUnsolvable);  // nothing to push it apart from
  // The maximum plan length is respected exactly.
  const auto p = tower_problem(8, 2, 2, 3);
  const Goal tg = make_goal(p.scene, ont, "put on top", p.main, "", p.secondary, "t");
  PlannerOptions o;
  o.max_length = p.actions - 1;
  EXPECT_EQ(planner.plan(p.scene, tg, o).status, PlanStatus::kUnsolvable);
  o.max_length = p.actions;
  EXPECT_EQ(planner.plan(p.scene, tg, o).status, PlanStatus::kSolved);
  o.max_expansions = 1;
  EXPECT_EQ(planner.plan(p.scene, tg, o).status, PlanStatus::kLimit);
}

}  // namespace
}  // namespace aploop::sec
