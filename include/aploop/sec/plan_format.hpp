#pragma once
// Printing plans: readable text, the versioned JSON plan format
// "aploop.plan/1" (docs/sec.md), and the short row form of a plan's SEC.
//   {"format": "aploop.plan/1", "status": "solved" | "unsolvable",
//    "plans": [{"steps": [{"action": "put on top", "main": "red apple",
//                          "secondary": "table", "primary": null, "sec_length": 4}],
//               "actions": 3, "sec_length": 12}], ...}

#include <string>

#include "aploop/sec/task.hpp"

namespace aploop::sec {

/// One step as text: "put on top: red apple -> table".
std::string step_text(const PlanStep& s);

/// The whole result as text; `max_plans` limits the plans printed.
std::string result_text(const TaskResult& r, const std::string& title, std::size_t max_plans);

/// The whole result as "aploop.plan/1" JSON (pretty-printed, newline at the end).
std::string result_json(const TaskResult& r, const std::vector<Target>& targets);

}  // namespace aploop::sec
