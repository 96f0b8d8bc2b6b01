#pragma once
// High-level knowledge as data (data/rules/kitchen.json, docs/sec.md): rules
// that expand a user's goal into atomic targets before SEC planning (spec
// "High-level knowledge": "a cutting action always takes place on a cutting
// board", "only liquids may be stirred"), and recipes: named, nestable lists
// of targets ("make a fruit salad" inside "prepare dinner").
//
//   {"format": "aploop.rules/1",
//    "rules": [{"name": "...", "actions": ["cut", "chop"],
//               "require": {"object": "main", "support_kind": "cutting board"},
//               "prepare": {"action": "put on top", "main": "main",
//                           "secondary_kind": "cutting board"}},
//              {"name": "...", "actions": ["pour"], "resolve": "container"}],
//    "recipes": {"salad": [{"action": "cut", "main": "cucumber", "secondary": "knife"},
//                          {"recipe": "other recipe"}]}}

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/sec/ontology.hpp"

namespace aploop::sec {

/// A target as the user names it: action and object names ("" = role unused).
struct Target {
  std::string action, main, primary, secondary;
};

/// The role of the target a requirement or preparation talks about.
enum class TargetRole { kMain, kPrimary, kSecondary };

struct Rule {
  std::string name;
  std::vector<const ActionDef*> actions;  ///< The target actions it applies to.
  /// Requirement on one of the target's objects: it has kind `kind` and/or
  /// rests on an object of kind `support_kind` (empty = no condition).
  bool has_requirement = false;
  TargetRole object = TargetRole::kMain;
  std::string kind, support_kind;
  /// How to establish the requirement: a target putting the role's object on
  /// the lowest-id present object of kind `prepare_secondary_kind`.
  bool has_preparation = false;
  const ActionDef* prepare_action = nullptr;
  std::string prepare_secondary_kind;
  bool optional = false;  ///< Skip (with a note) when no object of that kind exists.
  /// "pour X means pour the content of X": if main is absent and hidden in a
  /// present object, that object becomes main.
  bool resolve_container = false;
};

class RuleSet {
 public:
  /// Parses and validates against the ontology (unknown actions, roles or keys
  /// and recipe cycles are errors naming `source`).
  static RuleSet parse(std::string_view text, const std::string& source, const Ontology& ontology);
  static RuleSet load(const std::filesystem::path& path, const Ontology& ontology);

  [[nodiscard]] const std::vector<Rule>& rules() const { return rules_; }
  /// Rules that apply to `action`, in file order.
  [[nodiscard]] std::vector<const Rule*> rules_for(const ActionDef& action) const;
  [[nodiscard]] bool has_recipe(const std::string& name) const { return recipes_.count(name) > 0; }
  /// The atomic targets of a recipe, nested recipes expanded in order.
  [[nodiscard]] std::vector<Target> expand_recipe(const std::string& name) const;
  [[nodiscard]] std::vector<std::string> recipe_names() const;

 private:
  struct Item {
    std::optional<Target> target;
    std::string recipe;
  };
  std::vector<Rule> rules_;
  std::map<std::string, std::vector<Item>> recipes_;
  std::string source_;
};

}  // namespace aploop::sec
