#include "aploop/sec/task.hpp"

#include <set>

#include "aploop/core/error.hpp"

namespace aploop::sec {
namespace {

std::string& role_name(Target& t, TargetRole r) {
  return r == TargetRole::kMain ? t.main : (r == TargetRole::kPrimary ? t.primary : t.secondary);
}

// Is the rule's requirement met for `t` in `s`? `why` says what is missing.
bool requirement_holds(const Rule& rule, const Scene& s, Target t, std::string& why) {
  const std::string& name = role_name(t, rule.object);
  const auto i = s.find(name);
  if (!i) {
    why = "'" + name + "' is not in the scene";
    return false;
  }
  if (!rule.kind.empty() && !s.object(*i).has_kind(rule.kind)) {
    why = "'" + name + "' is not a " + rule.kind;
    return false;
  }
  if (!rule.support_kind.empty()) {
    const int sup = s.support(*i);
    if (sup == kNone || !s.object(sup).has_kind(rule.support_kind)) {
      why = "'" + name + "' rests on " + (sup == kNone ? "nothing" : "'" + s.name(sup) + "'") +
            ", not on a " + rule.support_kind;
      return false;
    }
  }
  return true;
}

void append(Plan& into, const Plan& part) {
  for (const auto& st : part.steps) into.steps.push_back(st);
  into.sec_length += part.sec_length;
  for (std::size_t k = 1; k < part.scenes.size(); ++k) into.scenes.push_back(part.scenes[k]);
}

}  // namespace

TaskResult plan_task(const Planner& planner, const Scene& start, const std::vector<Target>& targets,
                     const RuleSet* rules, const PlannerOptions& options,
                     const std::string& source) {
  require(!targets.empty(), source + ": no target to plan");
  TaskResult res;
  Plan prefix;
  prefix.scenes.push_back(start);
  const Ontology& ont = planner.ontology();

  auto fail = [&res](PlanStatus st, std::string msg) {
    res.status = st;
    res.message = std::move(msg);
    res.plans.clear();
    return res;
  };
  auto run = [&](const Target& t, bool all) -> PlanResult {
    const Scene& s = prefix.scenes.back();
    const Goal g = make_goal(s, ont, t.action, t.main, t.primary, t.secondary, source);
    PlannerOptions o = options;
    o.all = all;
    auto r = planner.plan(s, g, o);
    res.expanded += r.expanded;
    res.generated += r.generated;
    res.seconds += r.seconds;
    res.atomic.push_back(t);
    return r;
  };

  for (std::size_t k = 0; k < targets.size(); ++k) {
    Target t = targets[k];
    const Scene* s = &prefix.scenes.back();
    const ActionDef& action = ont.get(t.action);
    const auto applicable = rules ? rules->rules_for(action) : std::vector<const Rule*>{};
    for (const Rule* rule : applicable) {
      if (!rule->resolve_container) continue;
      const auto i = s->find(t.main);
      if (i && !s->present(*i)) {
        if (const auto c = s->container_of(*i)) {
          res.notes.push_back("rule '" + rule->name + "': '" + t.main + "' is inside '" +
                              s->name(*c) + "', so main is '" + s->name(*c) + "'");
          t.main = s->name(*c);
        }
      }
    }
    // Preparations: establish every requirement that does not hold yet.
    std::set<const Rule*> skipped;
    for (const Rule* rule : applicable) {
      if (!rule->has_requirement) continue;
      s = &prefix.scenes.back();
      std::string why;
      if (requirement_holds(*rule, *s, t, why)) continue;
      if (!rule->has_preparation)
        return fail(PlanStatus::kUnsolvable,
                    "rule '" + rule->name + "' forbids '" + action.name + "' here: " + why);
      const std::string& obj = role_name(t, rule->object);
      int place = kNone;
      for (std::size_t j = 0; j < s->size() && place == kNone; ++j) {
        if (s->present(j) && s->name(j) != obj &&
            s->object(j).has_kind(rule->prepare_secondary_kind))
          place = static_cast<int>(j);
      }
      if (place == kNone) {
        if (rule->optional) {
          skipped.insert(rule);
          res.notes.push_back("rule '" + rule->name + "' skipped: no " +
                              rule->prepare_secondary_kind + " in the scene");
          continue;
        }
        return fail(PlanStatus::kUnsolvable, "rule '" + rule->name + "': " + why +
                                                 " and there is no " +
                                                 rule->prepare_secondary_kind + " in the scene");
      }
      Target prep{rule->prepare_action->name, obj, "", s->name(place)};
      res.notes.push_back("rule '" + rule->name + "': " + why + "; first '" + prep.action + "' '" +
                          prep.main + "' on '" + prep.secondary + "'");
      const auto r = run(prep, false);
      if (r.status != PlanStatus::kSolved)
        return fail(r.status, "rule '" + rule->name + "': preparation failed: " + r.message);
      append(prefix, r.plans.front());
    }
    for (const Rule* rule : applicable) {
      std::string why;
      if (!rule->has_requirement || skipped.count(rule) > 0) continue;
      if (!requirement_holds(*rule, prefix.scenes.back(), t, why))
        return fail(PlanStatus::kUnsolvable, "rules conflict: after the preparations, rule '" +
                                                 rule->name + "' no longer holds (" + why + ")");
    }
    const bool last = k + 1 == targets.size();
    const auto r = run(t, last && options.all);
    if (r.status != PlanStatus::kSolved)
      return fail(r.status, "target " + std::to_string(k + 1) + " ('" + t.action + "' '" + t.main +
                                "'): " + r.message);
    if (!last) {
      append(prefix, r.plans.front());
      continue;
    }
    res.solutions = r.solutions;
    for (const auto& p : r.plans) {
      Plan full = prefix;
      append(full, p);
      res.plans.push_back(std::move(full));
    }
  }
  res.status = PlanStatus::kSolved;
  const auto& best = res.plans.front();
  res.message = std::to_string(res.atomic.size()) +
                " atomic target(s); best plan: " + std::to_string(best.actions()) +
                " action(s), SEC length " + std::to_string(best.sec_length);
  return res;
}

}  // namespace aploop::sec
