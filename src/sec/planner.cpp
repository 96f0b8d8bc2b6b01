#include "aploop/sec/planner.hpp"

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <queue>
#include <unordered_map>

#include "aploop/core/error.hpp"
#include "aploop/core/log.hpp"
#include "aploop/core/stopwatch.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/sec/affordance.hpp"
#include "aploop/sec/simulate.hpp"
#include "aploop/sec/structure.hpp"

namespace aploop::sec {
namespace {

// Tie-break key of one step: object ids (main, secondary, primary; none
// sorts last), then the action's number.
struct StepKey {
  int main = 0, secondary = INT_MAX, primary = INT_MAX, action = 0;
  auto operator<=>(const StepKey&) const = default;
};

StepKey key_of(const Scene& s, const ActionDef& a, const Binding& b) {
  StepKey k;
  k.main = s.object(b.main).id;
  if (b.secondary != kNone) k.secondary = s.object(b.secondary).id;
  if (b.primary != kNone) k.primary = s.object(b.primary).id;
  k.action = a.number;
  return k;
}

using Seq = std::vector<StepKey>;

// Lexicographic cost of a (partial) plan.
struct Cost {
  int actions = 0;
  int sec = 0;
  Seq seq;
};
bool cost_less(int a1, int s1, const Seq& q1, int a2, int s2, const Seq& q2) {
  if (a1 != a2) return a1 < a2;
  if (s1 != s2) return s1 < s2;
  return q1 < q2;
}

constexpr int kStepSec = 3;  // grasp + release + at least one relation between objects

}  // namespace

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kSolved:
      return "solved";
    case PlanStatus::kUnsolvable:
      return "unsolvable";
    case PlanStatus::kLimit:
      return "limit";
  }
  return "?";
}

std::string PlannerOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.at_least("max_length", max_length, 1);
  v.check(max_length <= 64, "max_length", max_length, "<= 64");
  v.check(max_plans >= 1, "max_plans", max_plans, ">= 1");
  v.check(max_expansions >= 1, "max_expansions", max_expansions, ">= 1");
  return v.message();
}

Goal make_goal(const Scene& scene, const Ontology& ontology, const std::string& action,
               const std::string& main, const std::string& primary, const std::string& secondary,
               const std::string& source) {
  Goal g;
  try {
    g.action = &ontology.get(action);
  } catch (const Error& e) {
    throw Error(source + ": target: " + e.what());
  }
  auto resolve = [&](const std::string& name, const char* role) -> int {
    const auto i = scene.find(name);
    require(i.has_value(),
            source + ": target " + role + " '" + name + "': no such object in the scene");
    require(scene.present(*i),
            source + ": target " + role + " '" + name + "' is absent (A) in the scene");
    return static_cast<int>(*i);
  };
  require(!main.empty(), source + ": target: a main object is required");
  g.binding.main = static_cast<std::size_t>(resolve(main, "main"));
  require(!scene.is_global_support(g.binding.main),
          source + ": target main '" + main + "' is the global support and cannot be manipulated");
  const auto& a = *g.action;
  if (a.has_secondary) {
    require(!secondary.empty(), source + ": target: '" + a.name + "' needs a secondary object");
    g.binding.secondary = resolve(secondary, "secondary");
  } else {
    require(secondary.empty(), source + ": target: '" + a.name +
                                   "' takes no secondary object (got '" + secondary + "')");
  }
  if (a.has_primary) {
    require(!primary.empty(), source + ": target: '" + a.name + "' needs a primary object");
    g.binding.primary = resolve(primary, "primary");
  } else {
    require(primary.empty(),
            source + ": target: '" + a.name + "' takes no primary object (got '" + primary + "')");
  }
  require(g.binding.second() != static_cast<int>(g.binding.main),
          source + ": target: main and the second object are both '" + main + "'");
  return g;
}

bool ranks_before(const Plan& a, const Plan& b) {
  if (a.actions() != b.actions()) return a.actions() < b.actions();
  if (a.sec_length != b.sec_length) return a.sec_length < b.sec_length;
  for (std::size_t k = 0; k < a.steps.size(); ++k) {
    const auto& x = a.steps[k];
    const auto& y = b.steps[k];
    const StepKey kx{x.main_id, x.secondary_id < 0 ? INT_MAX : x.secondary_id,
                     x.primary_id < 0 ? INT_MAX : x.primary_id, x.action->number};
    const StepKey ky{y.main_id, y.secondary_id < 0 ? INT_MAX : y.secondary_id,
                     y.primary_id < 0 ? INT_MAX : y.primary_id, y.action->number};
    if (kx != ky) return kx < ky;
  }
  return false;
}

Planner::Planner(const Ontology& ontology) : ontology_(&ontology) {
  for (std::size_t k = 0; k < ontology.actions().size(); ++k) {
    if (ontology.actions()[k].changes_structure) expandable_.push_back(k);
  }
}

std::vector<Planner::Successor> Planner::successors(const Scene& s) const {
  std::vector<Successor> out;
  std::vector<ShapeSummary> summaries(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) summaries[i] = summarize(s, i);
  for (const auto k : expandable_) {
    const auto& a = ontology_->actions()[k];
    for (std::size_t m = 0; m < s.size(); ++m) {
      if (!s.present(m) || s.is_global_support(m)) continue;
      if (!shapes_allowed(summaries[m], a.pre_main)) continue;  // cheap filter first
      Binding b;
      b.main = m;
      auto consider = [&](const Binding& bb) {
        const int second = bb.second();
        if (!action_allowed(s, a, bb, summaries[m], second == kNone ? nullptr : &summaries[second]))
          return;
        auto sim = simulate(s, a, bb);
        out.push_back({k, bb, std::move(sim.after), sim.sec_length});
      };
      if (!a.has_primary && !a.has_secondary) {
        consider(b);
        continue;
      }
      for (std::size_t j = 0; j < s.size(); ++j) {
        if (j == m || !s.present(j)) continue;
        Binding bb = b;
        (a.has_secondary ? bb.secondary : bb.primary) = static_cast<int>(j);
        consider(bb);
      }
    }
  }
  return out;
}

bool Planner::goal_holds(const Scene& s, const Goal& g) const {
  const int second = g.binding.second();
  const ShapeSummary main = summarize(s, g.binding.main);
  if (second == kNone) return action_allowed(s, *g.action, g.binding, main, nullptr);
  const ShapeSummary other = summarize(s, static_cast<std::size_t>(second));
  return action_allowed(s, *g.action, g.binding, main, &other);
}

void Planner::lower_bound(const Scene& s, const Goal& g, int& actions, int& sec) const {
  const auto& a = *g.action;
  const int target_min = a.effect.min_sec_length();
  if (goal_holds(s, g)) {
    actions = 1;
    sec = target_min;
    return;
  }
  // Every object in a tower the target forbids (around main or the second
  // object) has to be the main of an action of its own: no structure-changing
  // action moves an object that carries a tower, so a tower cannot leave with
  // its base, and one action moves one object.
  std::vector<char> blocker(s.size(), 0);
  std::vector<std::size_t> blockers;
  auto add_tower = [&](std::size_t center) {
    for (const auto j : tower_above(s, center)) {
      if (!blocker[j]) {
        blocker[j] = 1;
        blockers.push_back(j);
      }
    }
  };
  if (a.pre_main[2] != Cell::kAllowed) add_tower(g.binding.main);
  const int second = g.binding.second();
  if (a.checks_second() && second != kNone && !s.is_global_support(second) &&
      a.pre_second[2] != Cell::kAllowed)
    add_tower(static_cast<std::size_t>(second));
  if (blockers.empty()) {
    // Something else is missing (a start relation, a neighbour): at least one
    // action, which touches with the hand twice and changes one relation.
    actions = 2;
    sec = target_min + kStepSec;
    return;
  }
  actions = 1 + static_cast<int>(blockers.size());
  // The SEC part only matters among plans of exactly `actions` actions (the
  // cost is lexicographic), i.e. plans that move each blocker once and nothing
  // else. Moving b off its support breaks every contact b has then and makes
  // one new one, plus grasp and release: >= 3 + contacts(b), where a contact
  // between two blockers is broken only once. Relations between non-blockers
  // do not change before the target, so the target changes at least those of
  // its simulation here that involve no blocker.
  int total = 0;
  int shared = 0;
  for (const auto b : blockers) {
    for (std::size_t j = 0; j < s.size(); ++j) {
      if (j == b || !s.touching(b, j)) continue;
      ++total;
      if (blocker[j]) ++shared;
    }
    total += 3;
  }
  total -= shared / 2;
  int target = target_min;
  if (start_holds(s, a, g.binding)) {
    const auto sim = simulate(s, a, g.binding);
    int changes = sim.sec_length;
    for (const auto b : blockers) {
      for (std::size_t j = 0; j < sim.after.size(); ++j) {
        const Rel before = j < s.size() ? s.rel(b, j) : Rel::kA;
        // Pairs of two blockers are met twice; count them once.
        if (j != b && touching_changed(before, sim.after.rel(b, j)) &&
            !(j < s.size() && blocker[j] && j < b))
          --changes;
      }
    }
    target = std::max(target_min, changes);
  }
  sec = total + target;
}

Plan Planner::build_plan(const Scene& start,
                         const std::vector<std::pair<std::size_t, Binding>>& steps) const {
  Plan p;
  p.scenes.push_back(start);
  for (const auto& [k, b] : steps) {
    const auto& a = ontology_->actions()[k];
    const Scene& s = p.scenes.back();
    PlanStep st;
    st.action = &a;
    st.binding = b;
    st.main = s.name(b.main);
    st.main_id = s.object(b.main).id;
    if (b.primary != kNone) {
      st.primary = s.name(b.primary);
      st.primary_id = s.object(b.primary).id;
    }
    if (b.secondary != kNone) {
      st.secondary = s.name(b.secondary);
      st.secondary_id = s.object(b.secondary).id;
    }
    auto sim = simulate(s, a, b);
    st.sec_length = sim.sec_length;
    p.sec_length += sim.sec_length;
    p.steps.push_back(std::move(st));
    p.scenes.push_back(std::move(sim.after));
  }
  return p;
}

PlanResult Planner::plan(const Scene& start, const Goal& goal, const PlannerOptions& o) const {
  require_valid(o.validate());
  require(goal.action != nullptr, "planner: the goal has no action");
  start.validate("planner start scene");
  require(goal.binding.main < start.size() && start.present(goal.binding.main),
          "planner: the target's main object is absent");
  const int second = goal.binding.second();
  require(second == kNone || (static_cast<std::size_t>(second) < start.size() &&
                              start.present(static_cast<std::size_t>(second))),
          "planner: the target's second object is absent");
  Scene s = start;
  s.clear_vectors();  // ESEC vectors go stale as soon as anything moves
  const Stopwatch stopwatch;
  PlanResult r = o.all ? all(s, goal, o) : best(s, goal, o);
  r.seconds = stopwatch.elapsed_seconds();
  const auto& a = *goal.action;
  if (r.status == PlanStatus::kSolved) {
    const auto& p = r.plans.front();
    r.message = std::to_string(r.solutions) + " solution(s); best: " + std::to_string(p.actions()) +
                " action(s), SEC length " + std::to_string(p.sec_length);
  } else {
    const auto why = check_action(s, a, goal.binding);
    const std::string pre = "'" + a.name + "' on '" + s.name(goal.binding.main) + "'";
    r.message = (r.status == PlanStatus::kLimit
                     ? "search budget of " + std::to_string(o.max_expansions) +
                           " expanded scenes exhausted before a plan for " + pre + " was found"
                     : "no plan of at most " + std::to_string(o.max_length) +
                           " action(s) makes the preconditions of " + pre + " hold") +
                " (now: " + why.reason + ")";
  }
  // For --verbose: what the search did (results go to the caller).
  APLOOP_LOG(info, "planner: " + std::string(o.all ? "all plans" : "best plan") + " for '" +
                       a.name + "', " + to_string(r.status) + ": " + std::to_string(r.expanded) +
                       " scenes expanded, " + std::to_string(r.generated) + " generated, " +
                       std::to_string(r.solutions) + " solution(s), max length " +
                       std::to_string(o.max_length) + (o.use_bound ? ", bound on" : ", bound off") +
                       ", " + std::to_string(std::lround(r.seconds * 1e3)) + " ms");
  return r;
}

PlanResult Planner::best(const Scene& start, const Goal& goal, const PlannerOptions& o) const {
  struct Node {
    Scene scene;
    int g_a = 0, g_s = 0, f_a = 0, f_s = 0;
    int parent = -1;
    std::size_t action = 0;
    Binding binding;
    Seq seq;
    std::uint64_t hash = 0;
    bool terminal = false;
  };
  std::vector<Node> nodes;
  nodes.reserve(1024);
  auto worse = [&nodes](int x, int y) {  // priority_queue: top = smallest key
    const auto& a = nodes[x];
    const auto& b = nodes[y];
    return cost_less(b.f_a, b.f_s, b.seq, a.f_a, a.f_s, a.seq);
  };
  std::priority_queue<int, std::vector<int>, decltype(worse)> open(worse);
  std::unordered_map<std::uint64_t, std::vector<int>> best_of;  // state hash → best node(s)
  PlanResult r;
  const std::size_t target_index = ontology_->index_of(*goal.action);

  auto lookup = [&](const Scene& sc, std::uint64_t hash) -> int* {
    auto it = best_of.find(hash);
    if (it == best_of.end()) return nullptr;
    for (int& idx : it->second) {
      if (nodes[idx].scene.same_state(sc)) return &idx;
    }
    return nullptr;
  };
  // Pushes a state node, or a terminal node (the target executed) if the
  // target's preconditions hold there.
  auto push = [&](Node n) {
    int h_a = 0, h_s = 0;
    lower_bound(n.scene, goal, h_a, h_s);
    const bool at_goal = h_a == 1;  // the bound is 1 exactly where the target holds
    if (!o.use_bound) {
      h_a = 1;
      h_s = goal.action->effect.min_sec_length();
    }
    if (n.g_a + h_a > o.max_length) return;
    n.f_a = n.g_a + h_a;
    n.f_s = n.g_s + h_s;
    n.hash = n.scene.state_hash();
    if (int* slot = lookup(n.scene, n.hash)) {
      const auto& old = nodes[*slot];
      if (!cost_less(n.g_a, n.g_s, n.seq, old.g_a, old.g_s, old.seq)) return;
      nodes.push_back(std::move(n));
      *slot = static_cast<int>(nodes.size() - 1);
    } else {
      const auto h = n.hash;
      nodes.push_back(std::move(n));
      best_of[h].push_back(static_cast<int>(nodes.size() - 1));
    }
    const int idx = static_cast<int>(nodes.size() - 1);
    ++r.generated;
    open.push(idx);
    if (at_goal) {
      // The branch ends here with the target as its last action.
      Node t;
      t.parent = idx;
      t.action = target_index;
      t.binding = goal.binding;
      auto sim = simulate(nodes[idx].scene, *goal.action, goal.binding);
      t.g_a = t.f_a = nodes[idx].g_a + 1;
      t.g_s = t.f_s = nodes[idx].g_s + sim.sec_length;
      t.seq = nodes[idx].seq;
      t.seq.push_back(key_of(nodes[idx].scene, *goal.action, goal.binding));
      t.terminal = true;
      nodes.push_back(std::move(t));
      open.push(static_cast<int>(nodes.size() - 1));
    }
  };

  Node root;
  root.scene = start;
  push(std::move(root));
  while (!open.empty()) {
    const int idx = open.top();
    open.pop();
    if (nodes[idx].terminal) {
      std::vector<std::pair<std::size_t, Binding>> steps;
      for (int k = idx; k >= 0 && nodes[k].parent >= 0; k = nodes[k].parent) {
        steps.emplace_back(nodes[k].action, nodes[k].binding);
      }
      std::reverse(steps.begin(), steps.end());
      r.plans.push_back(build_plan(start, steps));
      r.solutions = 1;
      r.status = PlanStatus::kSolved;
      return r;
    }
    // Stale entry: a better prefix reached this scene after it was queued.
    if (const int* slot = lookup(nodes[idx].scene, nodes[idx].hash);
        slot == nullptr || *slot != idx)
      continue;
    if (goal_holds(nodes[idx].scene, goal)) continue;  // a branch ends at its first success
    if (r.expanded >= o.max_expansions) {
      r.status = PlanStatus::kLimit;
      return r;
    }
    ++r.expanded;
    const Scene scene = nodes[idx].scene;  // copy: nodes may reallocate below
    const int g_a = nodes[idx].g_a;
    const int g_s = nodes[idx].g_s;
    const Seq seq = nodes[idx].seq;
    for (auto& succ : successors(scene)) {
      Node c;
      c.parent = idx;
      c.action = succ.action;
      c.binding = succ.binding;
      c.g_a = g_a + 1;
      c.g_s = g_s + succ.sec_length;
      c.seq = seq;
      c.seq.push_back(key_of(scene, ontology_->actions()[succ.action], succ.binding));
      c.scene = std::move(succ.scene);
      push(std::move(c));
    }
  }
  r.status = PlanStatus::kUnsolvable;
  return r;
}

PlanResult Planner::all(const Scene& start, const Goal& goal, const PlannerOptions& o) const {
  PlanResult r;
  using Steps = std::vector<std::pair<std::size_t, Binding>>;
  std::vector<Plan> kept;  // the best max_plans so far
  std::vector<const Scene*> path;
  Steps steps;
  bool limit = false;
  const std::size_t target_index = ontology_->index_of(*goal.action);

  auto record = [&]() {
    ++r.solutions;
    Steps full = steps;
    full.emplace_back(target_index, goal.binding);
    Plan p = build_plan(start, full);
    if (kept.size() == o.max_plans && !ranks_before(p, kept.back())) return;
    kept.insert(std::upper_bound(kept.begin(), kept.end(), p, ranks_before), std::move(p));
    if (kept.size() > o.max_plans) kept.pop_back();
  };
  // Depth-first over the tree; `depth` = actions so far.
  auto dfs = [&](auto&& self, const Scene& s, int depth) -> void {
    if (limit) return;
    if (goal_holds(s, goal)) {
      record();
      return;
    }
    int h_a = 2, h_s = 0;  // not a goal: at least one action and the target
    if (o.use_bound) lower_bound(s, goal, h_a, h_s);
    if (depth + h_a > o.max_length) return;
    if (r.expanded >= o.max_expansions) {
      limit = true;
      return;
    }
    ++r.expanded;
    auto succ = successors(s);
    r.generated += succ.size();
    for (auto& c : succ) {
      // A repeated scene along the branch is a loop: the branch ends.
      bool loop = false;
      for (const Scene* p : path) {
        if (p->same_state(c.scene)) {
          loop = true;
          break;
        }
      }
      if (loop) continue;
      path.push_back(&c.scene);
      steps.emplace_back(c.action, c.binding);
      self(self, c.scene, depth + 1);
      steps.pop_back();
      path.pop_back();
    }
  };
  path.push_back(&start);
  dfs(dfs, start, 0);
  r.plans = std::move(kept);
  r.status = !r.plans.empty() ? PlanStatus::kSolved
                              : (limit ? PlanStatus::kLimit : PlanStatus::kUnsolvable);
  return r;
}

std::string check_plan(const Scene& start, const Goal& goal, const Plan& plan) {
  if (plan.steps.empty()) return "the plan is empty";
  if (plan.scenes.size() != plan.steps.size() + 1) return "the plan has no predicted scenes";
  Scene s = start;
  s.clear_vectors();
  int total = 0;
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    const auto& st = plan.steps[k];
    const auto c = check_action(s, *st.action, st.binding);
    if (!c.ok) return "step " + std::to_string(k + 1) + " ('" + st.action->name + "'): " + c.reason;
    const bool last = k + 1 == plan.steps.size();
    if (!last && !st.action->changes_structure)
      return "step " + std::to_string(k + 1) + " does not change the structure";
    if (last && (st.action != goal.action || !(st.binding == goal.binding)))
      return "the last step is not the target";
    auto sim = simulate(s, *st.action, st.binding);
    if (sim.sec_length != st.sec_length)
      return "step " + std::to_string(k + 1) + ": SEC length differs from the simulation";
    total += sim.sec_length;
    s = std::move(sim.after);
    s.validate("plan step " + std::to_string(k + 1));
    if (!s.same_state(plan.scenes[k + 1]))
      return "step " + std::to_string(k + 1) + ": predicted scene differs from the simulation";
  }
  if (total != plan.sec_length) return "total SEC length differs from the sum of the steps";
  return "";
}

}  // namespace aploop::sec
