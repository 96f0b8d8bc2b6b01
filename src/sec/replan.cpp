#include "aploop/sec/replan.hpp"

namespace aploop::sec {

std::vector<std::string> compare_scenes(const Scene& predicted, const Scene& observed) {
  std::vector<std::string> out;
  auto present_in = [](const Scene& s, const std::string& name) {
    const auto i = s.find(name);
    return i && s.present(*i);
  };
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    const auto& n = predicted.name(i);
    const bool p = predicted.present(i);
    const bool o = present_in(observed, n);
    if (p != o)
      out.push_back("'" + n + "': predicted " + (p ? "present" : "absent") +
                    (o ? ", observed present" : ", not observed"));
  }
  for (std::size_t i = 0; i < observed.size(); ++i) {
    if (observed.present(i) && !present_in(predicted, observed.name(i)))
      out.push_back("'" + observed.name(i) + "': observed but not predicted");
  }
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    const auto oi = observed.find(predicted.name(i));
    if (!oi || !predicted.present(i) || !observed.present(*oi)) continue;
    for (std::size_t j = i + 1; j < predicted.size(); ++j) {
      const auto oj = observed.find(predicted.name(j));
      if (!oj || !predicted.present(j) || !observed.present(*oj)) continue;
      const Rel a = predicted.rel(i, j);
      const Rel b = observed.rel(*oi, *oj);
      if (a != b)
        out.push_back("'" + predicted.name(i) + "'-'" + predicted.name(j) + "': predicted " +
                      to_char(a) + ", observed " + to_char(b));
    }
    auto sup = [](const Scene& s, int k) {
      return k == kNone ? std::string("nothing") : "'" + s.name(k) + "'";
    };
    const auto ps = sup(predicted, predicted.support(i));
    const auto os = sup(observed, observed.support(*oi));
    if (ps != os)
      out.push_back("'" + predicted.name(i) + "': predicted on " + ps + ", observed on " + os);
  }
  return out;
}

ReplanResult replan(const Planner& planner, const Scene& predicted, const Scene& observed,
                    const std::vector<Target>& targets, const RuleSet* rules,
                    const PlannerOptions& options, const std::string& source) {
  ReplanResult r;
  r.differences = compare_scenes(predicted, observed);
  r.deviated = !r.differences.empty();
  if (!r.deviated) {
    r.plan.status = PlanStatus::kSolved;
    r.plan.message = "the observation matches the prediction; continue with the plan";
    return r;
  }
  r.plan = plan_task(planner, observed, targets, rules, options, source);
  if (r.plan.status != PlanStatus::kSolved)
    r.plan.message = "no plan from the observed scene; escalate to the human: " + r.plan.message;
  return r;
}

}  // namespace aploop::sec
