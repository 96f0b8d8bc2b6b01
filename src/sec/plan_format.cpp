#include "aploop/sec/plan_format.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

namespace aploop::sec {

std::string step_text(const PlanStep& s) {
  std::string t = s.action->name + ": " + s.main;
  if (!s.secondary.empty()) t += " -> " + s.secondary;
  if (!s.primary.empty()) t += " (from " + s.primary + ")";
  return t;
}

std::string result_text(const TaskResult& r, const std::string& title, std::size_t max_plans) {
  std::ostringstream out;
  out << title << ": " << (r.status == PlanStatus::kSolved ? "solved" : "unsolvable") << " ("
      << r.message << ")\n";
  for (const auto& n : r.notes) out << "  note: " << n << "\n";
  for (std::size_t k = 0; k < r.plans.size() && k < max_plans; ++k) {
    const auto& p = r.plans[k];
    out << "plan " << k + 1 << ": " << p.actions() << " action(s), SEC length " << p.sec_length
        << "\n";
    for (std::size_t s = 0; s < p.steps.size(); ++s) {
      out << "  " << s + 1 << ". " << step_text(p.steps[s]) << "   [SEC " << p.steps[s].sec_length
          << "]\n";
    }
  }
  if (r.plans.size() > max_plans)
    out << "(" << r.plans.size() - max_plans << " more plan(s) not shown)\n";
  char buf[128];
  std::snprintf(buf, sizeof buf, "search: %zu scene(s) expanded, %zu generated, %.3f ms\n",
                r.expanded, r.generated, r.seconds * 1e3);
  out << buf;
  return out.str();
}

std::string result_json(const TaskResult& r, const std::vector<Target>& targets) {
  using nlohmann::json;
  json doc;
  doc["format"] = "aploop.plan/1";
  doc["status"] = r.status == PlanStatus::kSolved ? "solved" : "unsolvable";
  doc["message"] = r.message;
  if (r.status == PlanStatus::kLimit) doc["limit_reached"] = true;
  auto opt = [](const std::string& s) { return s.empty() ? json(nullptr) : json(s); };
  doc["targets"] = json::array();
  for (const auto& t : targets) {
    doc["targets"].push_back({{"action", t.action},
                              {"main", t.main},
                              {"primary", opt(t.primary)},
                              {"secondary", opt(t.secondary)}});
  }
  doc["plans"] = json::array();
  for (const auto& p : r.plans) {
    json steps = json::array();
    for (const auto& s : p.steps) {
      steps.push_back({{"action", s.action->name},
                       {"main", s.main},
                       {"secondary", opt(s.secondary)},
                       {"primary", opt(s.primary)},
                       {"sec_length", s.sec_length}});
    }
    doc["plans"].push_back(
        {{"steps", steps}, {"actions", p.actions()}, {"sec_length", p.sec_length}});
  }
  doc["notes"] = r.notes;
  doc["solutions"] = r.solutions;
  doc["expanded"] = r.expanded;
  doc["generated"] = r.generated;
  doc["seconds"] = r.seconds;
  return doc.dump(2) + "\n";
}

}  // namespace aploop::sec
