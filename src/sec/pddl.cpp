#include "aploop/sec/pddl.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "aploop/core/error.hpp"
#include "aploop/core/output.hpp"
#include "aploop/sec/binding.hpp"

namespace aploop::sec {
namespace {

constexpr int kSparePieces = 3;

const char* term_of(RoleRef r) {
  switch (r) {
    case RoleRef::kMain:
      return "?m";
    case RoleRef::kPrimary:
      return "?p";
    case RoleRef::kSecondary:
      return "?s";
    case RoleRef::kMainSupport:
      return "?ms";
    case RoleRef::kPrimarySupport:
      return "?ps";
    case RoleRef::kSecondarySupport:
      return "?ss";
    case RoleRef::kMainContent:
      return "?c";
    case RoleRef::kGlobal:
      return "?g";
    case RoleRef::kPiece:
      return "?x";
  }
  return "?";
}

// The extra parameters (besides ?m and the second object), in a fixed order.
const RoleRef kExtra[] = {RoleRef::kMainSupport,      RoleRef::kPrimarySupport,
                          RoleRef::kSecondarySupport, RoleRef::kMainContent,
                          RoleRef::kGlobal,           RoleRef::kPiece};

std::string pair_key(const std::string& a, const std::string& b) {
  return a < b ? a + " " + b : b + " " + a;
}

// One compiled action variant.
struct Compiled {
  std::string name;
  std::vector<std::string> params;  // terms in order
  std::vector<RoleRef> roles;  // role of each non-contact param (same order, contacts excluded)
  bool lifts = false;
  RoleRef lifted = RoleRef::kMain;
  bool keep = false;
  RoleRef kept = RoleRef::kMain;
  int k = 0;
  std::string text;
};

std::string topology(const std::string& x, const ShapeCells& c) {
  std::string out;
  if (c[0] != Cell::kAllowed)
    out += " (not (forall (?z - obj) (imply (touching " + x + " ?z) (on " + x + " ?z))))";
  if (c[1] != Cell::kAllowed)
    out += " (forall (?z - obj) (imply (touching " + x + " ?z) (or (on " + x + " ?z) (on ?z " + x +
           "))))";
  if (c[2] != Cell::kAllowed) out += " (forall (?z - obj) (not (on ?z " + x + ")))";
  return out;
}

bool exportable(const ActionDef& a) {
  for (const auto& e : a.effect.events) {
    if (e.op == EffectEvent::Op::kVanish) return false;
  }
  return true;
}

// Compiles `a` with k lifted contacts (k = 0 if it lifts nothing); `target`
// pins the objects and only adds (done).
Compiled compile(const ActionDef& a, int k, const Goal* target, const Scene& scene) {
  Compiled c;
  c.k = k;
  std::set<RoleRef> used{RoleRef::kMain};
  if (a.has_primary) used.insert(RoleRef::kPrimary);
  if (a.has_secondary) used.insert(RoleRef::kSecondary);
  for (const auto& s : a.effect.start) {
    used.insert(s.a);
    if (s.kind == StartConstraint::Kind::kRel || s.kind == StartConstraint::Kind::kSame ||
        s.kind == StartConstraint::Kind::kDiffer)
      used.insert(s.b);
  }
  for (const auto& e : a.effect.events) {
    used.insert(e.a);
    if (e.has_b) used.insert(e.b);
    for (const auto r : e.touch) used.insert(r);
    if (e.op == EffectEvent::Op::kLift) {
      c.lifts = true;
      c.lifted = e.a;
      c.keep = e.has_b;
      c.kept = e.b;
      // Lifting breaks the support relation: its support term is needed.
      used.insert(e.a == RoleRef::kMain        ? RoleRef::kMainSupport
                  : e.a == RoleRef::kSecondary ? RoleRef::kSecondarySupport
                                               : RoleRef::kPrimarySupport);
    }
  }
  std::ostringstream pre, eff;
  c.params.push_back("?m");
  c.roles.push_back(RoleRef::kMain);
  if (a.has_primary) {
    c.params.push_back("?p");
    c.roles.push_back(RoleRef::kPrimary);
  }
  if (a.has_secondary) {
    c.params.push_back("?s");
    c.roles.push_back(RoleRef::kSecondary);
  }
  for (const auto r : kExtra) {
    if (used.count(r)) {
      c.params.push_back(term_of(r));
      c.roles.push_back(r);
    }
  }
  for (int i = 1; i <= k; ++i) c.params.push_back("?o" + std::to_string(i));
  // Role bindings.
  pre << " (present ?m) (not (global ?m))";
  const char* second = a.has_secondary ? "?s" : (a.has_primary ? "?p" : nullptr);
  if (second) pre << " (present " << second << ") (not (= ?m " << second << "))";
  if (used.count(RoleRef::kMainSupport)) pre << " (on ?m ?ms)";
  if (used.count(RoleRef::kPrimarySupport)) pre << " (on ?p ?ps)";
  if (used.count(RoleRef::kSecondarySupport)) pre << " (on ?s ?ss)";
  if (used.count(RoleRef::kMainContent)) pre << " (inside ?c ?m)";
  if (used.count(RoleRef::kGlobal)) pre << " (global ?g)";
  if (used.count(RoleRef::kPiece)) pre << " (spare ?x)";
  if (target) {
    pre << " (= ?m " << pddl_name(scene.name(target->binding.main)) << ")";
    if (second)
      pre << " (= " << second << " " << pddl_name(scene.name(target->binding.second())) << ")";
  }
  // Topology layer.
  pre << topology("?m", a.pre_main);
  if (second && a.checks_second()) {
    const std::string t = topology(second, a.pre_second);
    if (!t.empty()) pre << " (or (global " << second << ") (and" << t << "))";
  }
  // SEC layer (start constraints) and the known relations they give.
  std::map<std::string, char> rel;  // known touching value of pairs of terms
  std::set<std::string> isolated;   // terms touching nothing outside `rel`
  for (const auto& s : a.effect.start) {
    const std::string x = term_of(s.a), y = term_of(s.b);
    using K = StartConstraint::Kind;
    switch (s.kind) {
      case K::kRel:
        pre << (s.rel == Rel::kT ? " (touching " + x + " " + y + ")"
                                 : " (not (touching " + x + " " + y + "))");
        rel[pair_key(x, y)] = s.rel == Rel::kT ? 'T' : 'N';
        break;
      case K::kSame:
        pre << " (= " << x << " " << y << ")";
        break;
      case K::kDiffer:
        pre << " (not (= " << x << " " << y << "))";
        break;
      case K::kExists:
        break;  // bound by (inside ?c ?m)
      case K::kMissing:
        pre << " (forall (?z - obj) (not (inside ?z " << x << ")))";
        break;
      case K::kKind:
        pre << " (kind-" << pddl_name(s.kind_name) << " " << x << ")";
        break;
      case K::kNotGlobal:
        pre << " (not (global " << x << "))";
        break;
    }
  }
  // Events, simulated symbolically; cost = hand events + touching changes.
  int cost = 0;
  std::map<std::string, bool> final_atoms;  // atom -> true (add) / false (del)
  auto set_rel = [&](const std::string& x, const std::string& y, char v) {
    auto it = rel.find(pair_key(x, y));
    char before =
        it != rel.end() ? it->second : (isolated.count(x) || isolated.count(y) ? 'N' : '?');
    if (before == '?')
      throw Error("pddl: action '" + a.name + "': the relation " + x + "-" + y +
                  " is not known at this event");
    if (before != v) ++cost;
    rel[pair_key(x, y)] = v;
    final_atoms["(touching " + x + " " + y + ")"] = v == 'T';
    final_atoms["(touching " + y + " " + x + ")"] = v == 'T';
  };
  for (const auto& e : a.effect.events) {
    const std::string x = term_of(e.a), y = e.has_b ? term_of(e.b) : "";
    using Op = EffectEvent::Op;
    switch (e.op) {
      case Op::kGrasp:
      case Op::kRelease:
        ++cost;
        break;
      case Op::kTouch:
        set_rel(x, y, 'T');
        break;
      case Op::kUntouch:
        set_rel(x, y, 'N');
        break;
      case Op::kLift: {
        std::set<std::string> contacts;
        for (int i = 1; i <= k; ++i) {
          const std::string o = "?o" + std::to_string(i);
          pre << " (touching " << x << " " << o << ")";
          if (e.has_b) pre << " (not (= " << o << " " << y << "))";
          for (int j = 1; j < i; ++j) pre << " (not (= " << o << " ?o" << j << "))";
          rel[pair_key(x, o)] = 'T';
          contacts.insert(o);
        }
        std::string any = e.has_b ? " (= ?z " + y + ")" : "";
        for (int i = 1; i <= k; ++i) any += " (= ?z ?o" + std::to_string(i) + ")";
        pre << " (forall (?z - obj) (imply (touching " << x << " ?z) (or" << any << ")))";
        isolated.insert(x);
        for (const auto& o : contacts) set_rel(x, o, 'N');
        const std::string sup = e.a == RoleRef::kMain        ? "?ms"
                                : e.a == RoleRef::kSecondary ? "?ss"
                                                             : "?ps";
        final_atoms["(on " + x + " " + sup + ")"] = false;
        break;
      }
      case Op::kPlace:
        set_rel(x, y, 'T');
        final_atoms["(on " + x + " " + y + ")"] = true;
        break;
      case Op::kSpawn:
        final_atoms["(spare ?x)"] = false;
        final_atoms["(present ?x)"] = true;
        isolated.insert("?x");
        for (const auto r : e.touch) set_rel("?x", term_of(r), 'T');
        if (e.has_b) final_atoms["(on ?x " + y + ")"] = true;
        break;
      case Op::kAppear:
        final_atoms["(inside " + x + " ?m)"] = false;
        final_atoms["(present " + x + ")"] = true;
        isolated.insert(x);
        set_rel(x, y, 'T');
        final_atoms["(on " + x + " " + y + ")"] = true;
        break;
      case Op::kVanish:
        throw Error("pddl: action '" + a.name + "' makes an object vanish (not exported)");
    }
  }
  // A support relation both removed and re-established ends as added.
  if (target) {
    eff << " (done)";
  } else {
    for (const auto& [atom, add] : final_atoms) eff << (add ? " " + atom : " (not " + atom + ")");
  }
  eff << " (increase (total-cost) " << kPddlActionWeight + cost << ")";
  c.name = (target ? "target-" : "") + pddl_name(a.name) + (c.lifts ? "-" + std::to_string(k) : "");
  std::ostringstream out;
  out << "  (:action " << c.name << "\n    :parameters (";
  for (std::size_t i = 0; i < c.params.size(); ++i) out << (i ? " " : "") << c.params[i];
  out << " - obj)\n    :precondition (and" << pre.str() << ")\n    :effect (and" << eff.str()
      << "))\n";
  c.text = out.str();
  return c;
}

}  // namespace

std::string pddl_name(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-') ? c : '_';
  }
  if (out.empty() || !std::isalpha(static_cast<unsigned char>(out[0]))) out = "o_" + out;
  return out;
}

PddlTexts to_pddl(const Scene& scene, const Goal& goal, const Ontology& ontology,
                  const Plan* best) {
  PddlTexts t;
  const int max_k = static_cast<int>(scene.size()) + kSparePieces - 1;
  std::set<std::string> kinds;
  for (std::size_t i = 0; i < scene.size(); ++i) {
    for (const auto& kd : scene.object(i).kinds) kinds.insert(pddl_name(kd));
  }
  for (const auto& a : ontology.actions()) {
    for (const auto& s : a.effect.start) {
      if (s.kind == StartConstraint::Kind::kKind) kinds.insert(pddl_name(s.kind_name));
    }
  }
  std::map<std::string, std::vector<Compiled>> by_action;  // action name -> variants
  std::ostringstream dom;
  dom << "; Generated by aploop from data/sec/ontology.json and effects.json (docs/sec.md).\n"
      << "; cost = " << kPddlActionWeight << " per action + its SEC length.\n"
      << "(define (domain aploop-sec)\n"
      << "  (:requirements :strips :typing :negative-preconditions :equality\n"
      << "                 :universal-preconditions :disjunctive-preconditions :action-costs)\n"
      << "  (:types obj)\n"
      << "  (:predicates (touching ?a ?b - obj) (on ?a ?b - obj) (global ?x - obj)\n"
      << "               (present ?x - obj) (inside ?x ?c - obj) (spare ?x - obj) (done)";
  for (const auto& k : kinds) dom << "\n               (kind-" << k << " ?x - obj)";
  dom << ")\n  (:functions (total-cost) - number)\n";
  auto emit = [&](const ActionDef& a, const Goal* target) {
    bool lifts = false;
    for (const auto& e : a.effect.events) lifts = lifts || e.op == EffectEvent::Op::kLift;
    for (int k = lifts ? 1 : 0; k <= (lifts ? max_k : 0); ++k) {
      auto c = compile(a, k, target, scene);
      dom << c.text;
      by_action[(target ? "target:" : "") + a.name].push_back(std::move(c));
    }
  };
  std::vector<std::string> skipped;
  for (const auto& a : ontology.actions()) {
    if (!a.changes_structure) continue;
    if (!exportable(a)) {
      skipped.push_back(a.name);
      continue;
    }
    emit(a, nullptr);
  }
  require(exportable(*goal.action),
          "pddl: the target action '" + goal.action->name + "' cannot be exported");
  emit(*goal.action, &goal);
  dom << ")\n";
  if (!skipped.empty()) {
    std::string list;
    for (const auto& s : skipped) list += (list.empty() ? "" : ", ") + s;
    t.domain = "; Not exported (SEC length depends on the load's contacts): " + list + "\n";
  }
  t.domain += dom.str();

  std::ostringstream pr;
  pr << "(define (problem aploop-sec-problem)\n  (:domain aploop-sec)\n  (:objects";
  for (std::size_t i = 0; i < scene.size(); ++i) pr << " " << pddl_name(scene.name(i));
  for (int p = 1; p <= kSparePieces; ++p) pr << " piece" << p;
  pr << " - obj)\n  (:init (= (total-cost) 0)";
  for (std::size_t i = 0; i < scene.size(); ++i) {
    const std::string x = pddl_name(scene.name(i));
    if (scene.present(i)) pr << "\n    (present " << x << ")";
    if (scene.is_global_support(i)) pr << " (global " << x << ")";
    if (scene.support(i) != kNone)
      pr << " (on " << x << " " << pddl_name(scene.name(scene.support(i))) << ")";
    if (scene.content(i) != kNone)
      pr << " (inside " << pddl_name(scene.name(scene.content(i))) << " " << x << ")";
    for (const auto& kd : scene.object(i).kinds)
      pr << " (kind-" << pddl_name(kd) << " " << x << ")";
    for (std::size_t j = 0; j < scene.size(); ++j) {
      if (j != i && scene.touching(i, j))
        pr << " (touching " << x << " " << pddl_name(scene.name(j)) << ")";
    }
  }
  for (int p = 1; p <= kSparePieces; ++p) pr << "\n    (spare piece" << p << ")";
  pr << ")\n  (:goal (done))\n  (:metric minimize (total-cost)))\n";
  t.problem = pr.str();

  if (best == nullptr) return t;
  // Our plan in the IPC format, with the same variants and parameter order.
  std::ostringstream pl;
  std::map<int, std::string> piece_slot;  // spawned object id -> spare name
  int next_slot = 1;
  long total = 0;
  for (std::size_t k = 0; k < best->steps.size(); ++k) {
    const auto& st = best->steps[k];
    const Scene& s = best->scenes[k];
    const bool last = k + 1 == best->steps.size();
    const auto it = by_action.find((last ? "target:" : "") + st.action->name);
    if (it == by_action.end()) {
      t.note = "the plan uses '" + st.action->name + "', which is not exported";
      t.plan.clear();
      return t;
    }
    const Compiled& c0 = it->second.front();
    const RoleValues roles(s, st.binding);
    auto name_of = [&](int idx) -> std::string {
      if (idx == kNone) return "?";
      const auto id = s.object(idx).id;
      if (s.object(idx).origin >= 0 || piece_slot.count(id)) {
        if (!piece_slot.count(id)) piece_slot[id] = "piece" + std::to_string(next_slot++);
        return piece_slot[id];
      }
      return pddl_name(s.name(idx));
    };
    std::vector<std::string> contacts;
    if (c0.lifts) {
      const int x = roles.get(c0.lifted);
      const int keep = c0.keep ? roles.get(c0.kept) : kNone;
      for (std::size_t j = 0; j < s.size(); ++j) {
        if (static_cast<int>(j) != x && static_cast<int>(j) != keep && s.touching(x, j))
          contacts.push_back(name_of(static_cast<int>(j)));
      }
    }
    const std::size_t variant = c0.lifts ? contacts.size() - 1 : 0;
    if (variant >= it->second.size()) {
      t.note = "step " + std::to_string(k + 1) + " lifts more contacts than exported";
      t.plan.clear();
      return t;
    }
    const Compiled& c = it->second[variant];
    pl << "(" << c.name;
    for (const auto r : c.roles) {
      if (r == RoleRef::kPiece) {
        pl << " piece" << next_slot;  // the slot this spawn takes
        continue;
      }
      pl << " " << name_of(roles.get(r));
    }
    for (const auto& o : contacts) pl << " " << o;
    pl << ")\n";
    // Spawned objects take the next slot (same order as the parameter above).
    if (k + 1 < best->scenes.size()) {
      const Scene& after = best->scenes[k + 1];
      for (std::size_t j = s.size(); j < after.size(); ++j)
        piece_slot[after.object(j).id] = "piece" + std::to_string(next_slot++);
    }
    total += kPddlActionWeight + st.sec_length;
  }
  pl << "; cost = " << total << " (general cost)\n";
  t.plan = pl.str();
  return t;
}

std::vector<std::string> stage_pddl(const std::filesystem::path& dir, const PddlTexts& t,
                                    StagedFiles& files) {
  std::vector<std::string> out;
  auto stage = [&](const char* name, const std::string& text) {
    const auto target = dir / name;
    const auto tmp = files.stage(target);
    std::ofstream file(tmp, std::ios::binary);
    file << text;
    file.close();
    require(static_cast<bool>(file), [&] { return target.string() + ": write failed"; });
    out.push_back(target.string());
  };
  stage("domain.pddl", t.domain);
  stage("problem.pddl", t.problem);
  if (!t.plan.empty()) stage("plan.txt", t.plan);
  return out;
}

std::vector<std::string> write_pddl(const std::filesystem::path& dir, const Scene& scene,
                                    const Goal& goal, const Ontology& ontology, const Plan* best) {
  const auto t = to_pddl(scene, goal, ontology, best);
  std::error_code ec;
  require(!std::filesystem::exists(dir, ec) || std::filesystem::is_directory(dir, ec),
          [&] { return dir.string() + ": exists and is not a folder"; });
  const bool created = std::filesystem::create_directories(dir, ec);
  require(!ec, [&] { return dir.string() + ": cannot create folder (" + ec.message() + ")"; });
  try {
    StagedFiles files;
    auto out = stage_pddl(dir, t, files);
    files.commit();
    return out;
  } catch (...) {
    if (created) std::filesystem::remove(dir, ec);  // empty again: nothing was committed
    throw;
  }
}

}  // namespace aploop::sec
