#include "aploop/sec/rules.hpp"

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "aploop/core/error.hpp"
#include "aploop/core/file_io.hpp"
#include "json_input.hpp"

namespace aploop::sec {
namespace {

using nlohmann::json;

using detail::check_keys;

std::string str(const json& j, const char* key, const std::string& where) {
  require(j.contains(key) && j[key].is_string(), where + ": '" + key + "' must be a string");
  return j[key].get<std::string>();
}

TargetRole parse_target_role(const std::string& s, const std::string& where) {
  if (s == "main") return TargetRole::kMain;
  if (s == "primary") return TargetRole::kPrimary;
  if (s == "secondary") return TargetRole::kSecondary;
  throw Error(where + ": unknown object role '" + s + "' (known: main, primary, secondary)");
}

}  // namespace

// A function-try-block: a value of an unexpected JSON type that a check
// missed still ends as one line naming the file.
RuleSet RuleSet::parse(std::string_view text, const std::string& source, const Ontology& ont) try {
  json doc = detail::parse_json_input(text, source);
  check_keys(doc, {"format", "comment", "rules", "recipes"}, source);
  require(doc.contains("format") && doc["format"] == "aploop.rules/1",
          source + ": missing or unsupported 'format' (expected \"aploop.rules/1\")");
  RuleSet set;
  set.source_ = source;
  auto action = [&](const json& j, const std::string& where) -> const ActionDef* {
    require(j.is_string(), where + ": an action name must be a string");
    const auto* a = ont.find(j.get<std::string>());
    require(a != nullptr, where + ": unknown action '" + j.get<std::string>() + "'");
    return a;
  };
  if (doc.contains("rules")) {
    require(doc["rules"].is_array(), source + ": 'rules' must be an array");
    for (std::size_t k = 0; k < doc["rules"].size(); ++k) {
      const auto& j = doc["rules"][k];
      std::string where = source + ": rules[" + std::to_string(k) + "]";
      check_keys(j, {"name", "actions", "require", "prepare", "optional", "resolve", "comment"},
                 where);
      Rule r;
      r.name = str(j, "name", where);
      where = source + ": rule '" + r.name + "'";
      require(j.contains("actions") && j["actions"].is_array() && !j["actions"].empty(),
              where + ": 'actions' must be a non-empty array");
      for (const auto& a : j["actions"]) r.actions.push_back(action(a, where));
      if (j.contains("require")) {
        const auto& q = j["require"];
        check_keys(q, {"object", "kind", "support_kind"}, where + ": require");
        r.has_requirement = true;
        r.object = parse_target_role(str(q, "object", where + ": require"), where + ": require");
        if (q.contains("kind")) r.kind = str(q, "kind", where + ": require");
        if (q.contains("support_kind"))
          r.support_kind = str(q, "support_kind", where + ": require");
        require(!r.kind.empty() || !r.support_kind.empty(),
                where + ": require needs 'kind' or 'support_kind'");
      }
      if (j.contains("prepare")) {
        require(r.has_requirement, where + ": 'prepare' without 'require'");
        require(!r.support_kind.empty(),
                where + ": 'prepare' can only establish a 'support_kind' requirement");
        const auto& p = j["prepare"];
        check_keys(p, {"action", "main", "secondary_kind"}, where + ": prepare");
        r.has_preparation = true;
        r.prepare_action = action(p["action"], where + ": prepare");
        require(r.prepare_action->has_secondary,
                where + ": prepare: '" + r.prepare_action->name + "' has no secondary object");
        require(str(p, "main", where + ": prepare") ==
                    std::string(r.object == TargetRole::kMain      ? "main"
                                : r.object == TargetRole::kPrimary ? "primary"
                                                                   : "secondary"),
                where + ": prepare: 'main' must be the required object's role");
        r.prepare_secondary_kind = str(p, "secondary_kind", where + ": prepare");
      }
      if (j.contains("optional")) {
        require(j["optional"].is_boolean(), where + ": 'optional' must be true or false");
        r.optional = j["optional"].get<bool>();
      }
      if (j.contains("resolve")) {
        require(j["resolve"] == "container",
                where + ": 'resolve' must be \"container\" (the object main is hidden in)");
        r.resolve_container = true;
      }
      require(r.has_requirement || r.resolve_container,
              where + ": a rule needs 'require' or 'resolve'");
      for (const auto* a : r.actions) {
        const bool ok = r.object == TargetRole::kMain ||
                        (r.object == TargetRole::kPrimary && a->has_primary) ||
                        (r.object == TargetRole::kSecondary && a->has_secondary);
        require(ok, where + ": action '" + a->name + "' has no such object role");
      }
      set.rules_.push_back(std::move(r));
    }
  }
  if (doc.contains("recipes")) {
    require(doc["recipes"].is_object(), source + ": 'recipes' must be an object of name: [items]");
    for (const auto& [name, items] : doc["recipes"].items()) {
      const std::string where = source + ": recipe '" + name + "'";
      require(items.is_array() && !items.empty(), where + ": must be a non-empty array");
      std::vector<Item> list;
      for (std::size_t k = 0; k < items.size(); ++k) {
        const auto& it = items[k];
        const std::string w = where + ": item " + std::to_string(k + 1);
        check_keys(it, {"recipe", "action", "main", "primary", "secondary"}, w);
        Item item;
        if (it.contains("recipe")) {
          require(it.size() == 1, w + ": a recipe reference takes no other keys");
          item.recipe = str(it, "recipe", w);
        } else {
          Target t;
          t.action = action(it.value("action", json()), w)->name;
          t.main = str(it, "main", w);
          if (it.contains("primary")) t.primary = str(it, "primary", w);
          if (it.contains("secondary")) t.secondary = str(it, "secondary", w);
          item.target = t;
        }
        list.push_back(std::move(item));
      }
      set.recipes_[name] = std::move(list);
    }
    // References must exist and must not form a cycle.
    for (const auto& [name, items] : set.recipes_) {
      for (const auto& it : items) {
        require(it.recipe.empty() || set.recipes_.count(it.recipe) > 0,
                source + ": recipe '" + name + "': unknown recipe '" + it.recipe + "'");
      }
    }
    for (const auto& [name, items] : set.recipes_) (void)set.expand_recipe(name);
  }
  return set;
} catch (const json::exception& e) {
  throw Error(source + ": " + std::string(e.what()));
}

RuleSet RuleSet::load(const std::filesystem::path& path, const Ontology& ontology) {
  return parse(read_text_file(path), path.string(), ontology);
}

std::vector<const Rule*> RuleSet::rules_for(const ActionDef& action) const {
  std::vector<const Rule*> out;
  for (const auto& r : rules_) {
    for (const auto* a : r.actions) {
      if (a == &action) {
        out.push_back(&r);
        break;
      }
    }
  }
  return out;
}

std::vector<Target> RuleSet::expand_recipe(const std::string& name) const {
  std::vector<Target> out;
  std::vector<std::string> stack;
  std::function<void(const std::string&)> expand = [&](const std::string& n) {
    for (const auto& s : stack) {
      require(s != n,
              source_ + ": recipe '" + n + "' contains itself (via '" + stack.back() + "')");
    }
    const auto it = recipes_.find(n);
    require(it != recipes_.end(), source_ + ": unknown recipe '" + n + "'");
    stack.push_back(n);
    for (const auto& item : it->second) {
      if (item.target) {
        out.push_back(*item.target);
      } else {
        expand(item.recipe);
      }
    }
    stack.pop_back();
  };
  expand(name);
  return out;
}

std::vector<std::string> RuleSet::recipe_names() const {
  std::vector<std::string> out;
  for (const auto& [name, items] : recipes_) out.push_back(name);
  return out;
}

}  // namespace aploop::sec
