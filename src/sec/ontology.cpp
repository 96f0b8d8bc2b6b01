#include "aploop/sec/ontology.hpp"

#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "aploop/core/data_dir.hpp"
#include "aploop/core/error.hpp"
#include "aploop/core/file_io.hpp"
#include "json_input.hpp"

namespace aploop::sec {
namespace {

using nlohmann::json;

json parse_json(std::string_view text, const std::string& source) {
  return detail::parse_json_input(text, source);
}

using detail::check_keys;

std::string get_string(const json& j, const std::string& key, const std::string& where) {
  require(j.at(key).is_string(), where + ": '" + key + "' must be a string");
  return j.at(key).get<std::string>();
}

ShapeCells parse_cells(const json& j, const std::string& key, const std::string& where,
                       bool allow_na) {
  const std::string s = get_string(j, key, where);
  require(s.size() == 3,
          where + ": '" + key + "' must have 3 cells (shapes 1, 2, 3), got '" + s + "'");
  ShapeCells cells{};
  for (std::size_t k = 0; k < 3; ++k) {
    switch (s[k]) {
      case 'y':
        cells[k] = Cell::kAllowed;
        break;
      case 'x':
        cells[k] = Cell::kForbidden;
        break;
      case 'n':
        require(allow_na, where + ": '" + key + "' cannot be 'n' (not applicable)");
        cells[k] = Cell::kNotApplicable;
        break;
      default:
        throw Error(where + ": '" + key + "' cell '" + std::string(1, s[k]) + "' is not y, x or n");
    }
  }
  const bool any_na = cells[0] == Cell::kNotApplicable || cells[1] == Cell::kNotApplicable ||
                      cells[2] == Cell::kNotApplicable;
  const bool all_na = cells[0] == Cell::kNotApplicable && cells[1] == Cell::kNotApplicable &&
                      cells[2] == Cell::kNotApplicable;
  require(!any_na || all_na, where + ": '" + key + "' mixes 'n' with y/x");
  return cells;
}

RoleRef parse_role(const json& j, const std::string& where) {
  require(j.is_string(), where + ": a role must be a string, got " + j.dump());
  RoleRef r{};
  require(parse_role_ref(j.get<std::string>(), r), [&] {
    return where + ": unknown role '" + j.get<std::string>() + "' (known: " + role_ref_names() +
           ")";
  });
  return r;
}

StartConstraint parse_constraint(const json& j, const std::string& where) {
  require(j.is_object() && j.size() >= 1, where + ": a start constraint must be an object");
  StartConstraint c;
  auto pair = [&](const char* key) {
    require(j[key].is_array() && j[key].size() == 2, where + ": '" + key + "' needs two roles");
    c.a = parse_role(j[key][0], where);
    c.b = parse_role(j[key][1], where);
  };
  if (j.contains("rel")) {
    check_keys(j, {"rel", "is"}, where, {"rel", "is"});
    c.kind = StartConstraint::Kind::kRel;
    pair("rel");
    const std::string is = get_string(j, "is", where);
    const auto r = is.size() == 1 ? rel_from_char(is[0]) : std::nullopt;
    require(r.has_value(), where + ": 'is' must be T, N or A");
    c.rel = *r;
  } else if (j.contains("same")) {
    check_keys(j, {"same"}, where);
    c.kind = StartConstraint::Kind::kSame;
    pair("same");
  } else if (j.contains("differ")) {
    check_keys(j, {"differ"}, where);
    c.kind = StartConstraint::Kind::kDiffer;
    pair("differ");
  } else if (j.contains("exists")) {
    check_keys(j, {"exists"}, where);
    c.kind = StartConstraint::Kind::kExists;
    c.a = parse_role(j["exists"], where);
  } else if (j.contains("missing")) {
    check_keys(j, {"missing"}, where);
    c.kind = StartConstraint::Kind::kMissing;
    c.a = parse_role(j["missing"], where);
  } else if (j.contains("not_global")) {
    check_keys(j, {"not_global"}, where);
    c.kind = StartConstraint::Kind::kNotGlobal;
    c.a = parse_role(j["not_global"], where);
  } else if (j.contains("kind")) {
    check_keys(j, {"kind"}, where);
    require(j["kind"].is_array() && j["kind"].size() == 2 && j["kind"][1].is_string(),
            where + ": 'kind' needs [role, kind]");
    c.kind = StartConstraint::Kind::kKind;
    c.a = parse_role(j["kind"][0], where);
    c.kind_name = j["kind"][1].get<std::string>();
  } else {
    throw Error(where + ": unknown start constraint " + j.dump() +
                " (known: rel, same, differ, exists, missing, not_global, kind)");
  }
  return c;
}

EffectEvent parse_event(const json& j, const std::string& where) {
  require(j.is_object() && j.contains("op") && j["op"].is_string(),
          where + ": an event needs an 'op'");
  using Op = EffectEvent::Op;
  static const std::map<std::string, Op> kOps = {
      {"grasp", Op::kGrasp},     {"release", Op::kRelease}, {"touch", Op::kTouch},
      {"untouch", Op::kUntouch}, {"lift", Op::kLift},       {"place", Op::kPlace},
      {"spawn", Op::kSpawn},     {"appear", Op::kAppear},   {"vanish", Op::kVanish}};
  const std::string op = j["op"].get<std::string>();
  const auto it = kOps.find(op);
  require(it != kOps.end(), where + ": unknown op '" + op +
                                "' (known: grasp, release, touch, untouch, lift, place, spawn, "
                                "appear, vanish)");
  EffectEvent e;
  e.op = it->second;
  switch (e.op) {
    case Op::kGrasp:
    case Op::kRelease:
      check_keys(j, {"op", "object"}, where, {"object"});
      e.a = parse_role(j["object"], where);
      break;
    case Op::kTouch:
    case Op::kUntouch:
      check_keys(j, {"op", "a", "b"}, where, {"a", "b"});
      e.a = parse_role(j["a"], where);
      e.b = parse_role(j["b"], where);
      e.has_b = true;
      break;
    case Op::kLift:
      check_keys(j, {"op", "object", "keep"}, where, {"object"});
      e.a = parse_role(j["object"], where);
      if (j.contains("keep")) {
        e.b = parse_role(j["keep"], where);
        e.has_b = true;
      }
      break;
    case Op::kPlace:
    case Op::kAppear:
      check_keys(j, {"op", "object", "on"}, where, {"object", "on"});
      e.a = parse_role(j["object"], where);
      e.b = parse_role(j["on"], where);
      e.has_b = true;
      break;
    case Op::kVanish:
      check_keys(j, {"op", "object", "into"}, where, {"object", "into"});
      e.a = parse_role(j["object"], where);
      e.b = parse_role(j["into"], where);
      e.has_b = true;
      break;
    case Op::kSpawn:
      check_keys(j, {"op", "name", "touch", "on"}, where, {"name", "touch"});
      e.a = RoleRef::kPiece;
      e.name = get_string(j, "name", where);
      require(j["touch"].is_array(), where + ": 'touch' must be an array of roles");
      for (const auto& r : j["touch"]) e.touch.push_back(parse_role(r, where));
      if (j.contains("on")) {
        e.b = parse_role(j["on"], where);
        e.has_b = true;
      }
      break;
  }
  return e;
}

// Cross-checks an effect against the action's roles and flag: the data must
// not contradict itself (a role the action does not have, a lifted object
// left resting on nothing, a "changes structure" flag the events deny).
void check_effect(const ActionDef& a, const std::string& where) {
  bool spawned = false;
  auto check_ref = [&](RoleRef r, const std::string& w) {
    const bool primary = r == RoleRef::kPrimary || r == RoleRef::kPrimarySupport;
    const bool secondary = r == RoleRef::kSecondary || r == RoleRef::kSecondarySupport;
    require(!primary || a.has_primary,
            w + ": uses role '" + to_string(r) + "' but the action has no primary object");
    require(!secondary || a.has_secondary,
            w + ": uses role '" + to_string(r) + "' but the action has no secondary object");
    require(r != RoleRef::kPiece || spawned, w + ": uses 'piece' before a spawn event");
  };
  for (std::size_t k = 0; k < a.effect.start.size(); ++k) {
    const auto& c = a.effect.start[k];
    const std::string w = where + ": start[" + std::to_string(k) + "]";
    require(c.a != RoleRef::kPiece && c.b != RoleRef::kPiece, w + ": 'piece' does not exist yet");
    check_ref(c.a, w);
    check_ref(c.b, w);
  }
  std::map<RoleRef, bool> lifted;
  for (std::size_t k = 0; k < a.effect.events.size(); ++k) {
    const auto& e = a.effect.events[k];
    const std::string w = where + ": event " + std::to_string(k + 1);
    if (e.op == EffectEvent::Op::kSpawn) {
      require(!spawned, w + ": only one spawn per action");
      for (const auto r : e.touch) check_ref(r, w);
      if (e.has_b) check_ref(e.b, w);
      spawned = true;
      lifted[RoleRef::kPiece] = !e.has_b;
      continue;
    }
    check_ref(e.a, w);
    if (e.has_b) check_ref(e.b, w);
    if (e.op == EffectEvent::Op::kLift) lifted[e.a] = true;
    if (e.op == EffectEvent::Op::kPlace) lifted[e.a] = false;
  }
  for (const auto& [role, up] : lifted) {
    require(!up, where + ": '" + to_string(role) +
                     "' is lifted but never placed (it would rest on nothing)");
  }
  require(a.changes_structure == a.effect.changes_objects(),
          where + ": 'changes_structure' is " + (a.changes_structure ? "true" : "false") +
              " in the ontology but the effect " +
              (a.effect.changes_objects() ? "changes" : "does not change") +
              " relations between objects");
}

}  // namespace

// A function-try-block: a value of an unexpected JSON type that a check
// missed still ends as one line naming the files, not as a nlohmann exception.
Ontology Ontology::parse(std::string_view ontology_json, const std::string& osrc,
                         std::string_view effects_json, const std::string& esrc) try {
  const json doc = parse_json(ontology_json, osrc);
  check_keys(doc, {"format", "comment", "actions"}, osrc, {"format", "actions"});
  require(doc["format"] == "aploop.ontology/1",
          osrc + ": unsupported format (expected \"aploop.ontology/1\")");
  require(doc["actions"].is_array() && !doc["actions"].empty(),
          osrc + ": 'actions' must be a non-empty array");
  Ontology ont;
  std::set<std::string> names;
  std::set<int> numbers;
  for (std::size_t k = 0; k < doc["actions"].size(); ++k) {
    const auto& j = doc["actions"][k];
    std::string where = osrc + ": actions[" + std::to_string(k) + "]";
    check_keys(j,
               {"number", "name", "aliases", "type", "goal", "category", "roles", "pre_main",
                "pre_second", "post", "changes_structure", "knowledge", "primitives", "example"},
               where,
               {"number", "name", "type", "goal", "category", "roles", "pre_main", "pre_second",
                "post", "changes_structure", "primitives"});
    ActionDef a;
    a.name = get_string(j, "name", where);
    where = osrc + ": action '" + a.name + "'";
    a.number = static_cast<int>(detail::json_integer(
        j["number"], 1, std::numeric_limits<int>::max(), where + ": 'number'"));
    require(numbers.insert(a.number).second,
            where + ": number " + std::to_string(a.number) + " is used twice");
    require(names.insert(a.name).second, where + ": the name is used twice");
    if (j.contains("aliases")) {
      require(j["aliases"].is_array(), where + ": 'aliases' must be an array");
      for (const auto& al : j["aliases"]) {
        require(al.is_string(), where + ": aliases must be strings");
        a.aliases.push_back(al.get<std::string>());
        require(names.insert(a.aliases.back()).second,
                where + ": alias '" + a.aliases.back() + "' is used twice");
      }
    }
    require(j["type"].is_number_integer() && j["type"].get<int>() >= 1 && j["type"].get<int>() <= 3,
            where + ": 'type' must be 1, 2 or 3");
    a.type = j["type"].get<int>();
    a.goal = get_string(j, "goal", where);
    a.category = get_string(j, "category", where);
    require(j["roles"].is_array() && !j["roles"].empty() && j["roles"][0] == "main",
            where + ": 'roles' must start with \"main\"");
    for (std::size_t r = 1; r < j["roles"].size(); ++r) {
      const std::string role = j["roles"][r].is_string() ? j["roles"][r].get<std::string>() : "";
      if (role == "primary") {
        a.has_primary = true;
      } else if (role == "secondary") {
        a.has_secondary = true;
      } else {
        throw Error(where + ": unknown role '" + j["roles"][r].dump() +
                    "' (known: main, primary, secondary)");
      }
    }
    require(!(a.has_primary && a.has_secondary),
            where + ": at most one second object (primary or secondary) per action");
    a.pre_main = parse_cells(j, "pre_main", where, false);
    a.pre_second = parse_cells(j, "pre_second", where, true);
    a.post = parse_cells(j, "post", where, false);
    require(!a.checks_second() || a.has_primary || a.has_secondary,
            where + ": 'pre_second' has y/x cells but the action has no second object");
    require(j["changes_structure"].is_boolean(), where + ": 'changes_structure' must be a boolean");
    a.changes_structure = j["changes_structure"].get<bool>();
    if (j.contains("knowledge")) a.knowledge = get_string(j, "knowledge", where);
    if (j.contains("example")) a.example = get_string(j, "example", where);
    require(j["primitives"].is_array(), where + ": 'primitives' must be an array of strings");
    for (const auto& p : j["primitives"]) {
      require(p.is_string(), where + ": 'primitives' must be an array of strings");
      const std::string s = p.get<std::string>();
      // Placeholders must name a role the action has.
      for (std::size_t open = s.find('{'); open != std::string::npos;
           open = s.find('{', open + 1)) {
        const auto close = s.find('}', open);
        require(close != std::string::npos, where + ": primitive '" + s + "' has an unclosed '{'");
        const std::string role = s.substr(open + 1, close - open - 1);
        const bool ok = role == "main" || role == "main_support" || role == "global" ||
                        ((role == "primary" || role == "primary_support") && a.has_primary) ||
                        ((role == "secondary" || role == "secondary_support") && a.has_secondary);
        require(ok, where + ": primitive '" + s + "' uses role '" + role +
                        "' which the action does not have");
      }
      a.primitives.push_back(s);
    }
    ont.actions_.push_back(std::move(a));
  }

  const json eff = parse_json(effects_json, esrc);
  check_keys(eff, {"format", "comment", "effects"}, esrc, {"format", "effects"});
  require(eff["format"] == "aploop.effects/1",
          esrc + ": unsupported format (expected \"aploop.effects/1\")");
  require(eff["effects"].is_object(), esrc + ": 'effects' must be an object keyed by action name");
  std::set<std::string> defined;
  for (const auto& [name, j] : eff["effects"].items()) {
    const std::string where = esrc + ": action '" + name + "'";
    ActionDef* a = nullptr;
    for (auto& cand : ont.actions_) {
      if (cand.name == name) a = &cand;
    }
    require(a != nullptr, where + ": unknown action (not in " + osrc + ")");
    defined.insert(name);
    check_keys(j, {"doc", "start", "events"}, where, {"start", "events"});
    if (j.contains("doc")) a->effect.doc = get_string(j, "doc", where);
    require(j["start"].is_array(), where + ": 'start' must be an array");
    for (std::size_t k = 0; k < j["start"].size(); ++k) {
      a->effect.start.push_back(
          parse_constraint(j["start"][k], where + ": start[" + std::to_string(k) + "]"));
    }
    require(j["events"].is_array() && !j["events"].empty(),
            where + ": 'events' must be a non-empty array");
    for (std::size_t k = 0; k < j["events"].size(); ++k) {
      a->effect.events.push_back(
          parse_event(j["events"][k], where + ": event " + std::to_string(k + 1)));
    }
    check_effect(*a, where);
  }
  for (const auto& a : ont.actions_) {
    require(defined.count(a.name) > 0, esrc + ": action '" + a.name + "' has no effect definition");
  }
  return ont;
} catch (const json::exception& e) {
  throw Error(osrc + " / " + esrc + ": " + std::string(e.what()));
}

Ontology Ontology::load(const std::filesystem::path& dir) {
  const auto o = dir / "ontology.json";
  const auto e = dir / "effects.json";
  return parse(read_text_file(o), o.string(), read_text_file(e), e.string());
}

std::filesystem::path Ontology::default_dir() { return data_dir() / "sec"; }

const Ontology& Ontology::builtin() {
  static const Ontology ont = load(default_dir());  // thread-safe one-time load
  return ont;
}

const ActionDef* Ontology::find(std::string_view name) const {
  for (const auto& a : actions_) {
    if (a.name == name) return &a;
    for (const auto& al : a.aliases) {
      if (al == name) return &a;
    }
  }
  return nullptr;
}

const ActionDef& Ontology::get(std::string_view name) const {
  if (const auto* a = find(name)) return *a;
  std::string known;
  for (const auto& a : actions_) {
    if (!known.empty()) known += ", ";
    known += "'" + a.name + "'";
  }
  throw Error("unknown action '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace aploop::sec
