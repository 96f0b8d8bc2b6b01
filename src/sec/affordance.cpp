#include "aploop/sec/affordance.hpp"

#include <Eigen/Geometry>
#include <cstdio>

namespace aploop::sec {
namespace {

std::string q(const Scene& s, int i) { return i == kNone ? "(none)" : "'" + s.name(i) + "'"; }

bool role_check(const Scene& scene, const ActionDef& a, const Binding& b, std::string* reason) {
  auto fail = [reason](std::string msg) {
    if (reason) *reason = std::move(msg);
    return false;
  };
  const std::size_t n = scene.size();
  if (b.main >= n || !scene.present(b.main)) return fail("main is absent");
  if (scene.is_global_support(b.main))
    return fail("main " + q(scene, b.main) + " is the global support and cannot be manipulated");
  auto check_second = [&](bool has, int obj, const char* role) {
    if (!has) {
      if (obj != kNone) return fail(std::string("'") + a.name + "' takes no " + role + " object");
      return true;
    }
    if (obj == kNone) return fail(std::string("'") + a.name + "' needs a " + role + " object");
    if (static_cast<std::size_t>(obj) >= n || !scene.present(obj))
      return fail(std::string("the ") + role + " object is absent");
    if (static_cast<std::size_t>(obj) == b.main)
      return fail(std::string("main and the ") + role + " object are the same");
    return true;
  };
  return check_second(a.has_primary, b.primary, "primary") &&
         check_second(a.has_secondary, b.secondary, "secondary");
}

}  // namespace

bool start_holds(const Scene& scene, const ActionDef& action, const Binding& b,
                 std::string* reason) {
  const RoleValues roles(scene, b);
  for (const auto& c : action.effect.start) {
    const int x = roles.get(c.a);
    const int y = roles.get(c.b);
    bool ok = true;
    std::string why;
    using K = StartConstraint::Kind;
    switch (c.kind) {
      case K::kRel:
        ok = x != kNone && y != kNone && scene.rel(x, y) == c.rel;
        if (!ok && reason) {
          why = to_string(c.a) + " " + q(scene, x) + " and " + to_string(c.b) + " " + q(scene, y) +
                " must be " + to_char(c.rel) +
                (x != kNone && y != kNone
                     ? std::string(" at the start, are ") + to_char(scene.rel(x, y))
                     : std::string(""));
        }
        break;
      case K::kSame:
        ok = x != kNone && x == y;
        if (!ok && reason)
          why =
              to_string(c.a) + " " + q(scene, x) + " must be " + to_string(c.b) + " " + q(scene, y);
        break;
      case K::kDiffer:
        ok = x == kNone || x != y;
        if (!ok && reason)
          why = to_string(c.a) + " and " + to_string(c.b) + " must differ, both are " + q(scene, x);
        break;
      case K::kExists:
        ok = x != kNone;
        if (!ok && reason) why = to_string(c.a) + " does not exist";
        break;
      case K::kMissing:
        ok = x == kNone;
        if (!ok && reason) why = to_string(c.a) + " must not exist, is " + q(scene, x);
        break;
      case K::kKind:
        ok = x != kNone && scene.object(x).has_kind(c.kind_name);
        if (!ok && reason) why = to_string(c.a) + " " + q(scene, x) + " is not a " + c.kind_name;
        break;
      case K::kNotGlobal:
        ok = x == kNone || !scene.is_global_support(x);
        if (!ok && reason) why = to_string(c.a) + " " + q(scene, x) + " is the global support";
        break;
    }
    if (!ok) {
      if (reason) *reason = "start SEM violated: " + why;
      return false;
    }
  }
  return true;
}

bool action_allowed(const Scene& scene, const ActionDef& a, const Binding& b,
                    const ShapeSummary& main, const ShapeSummary* second_summary) {
  if (!role_check(scene, a, b, nullptr)) return false;
  if (!shapes_allowed(main, a.pre_main)) return false;
  const int second = b.second();
  if (a.checks_second() && second != kNone && !scene.is_global_support(second) &&
      (second_summary == nullptr || !shapes_allowed(*second_summary, a.pre_second)))
    return false;
  return start_holds(scene, a, b, nullptr);
}

CheckResult check_action(const Scene& scene, const ActionDef& a, const Binding& b) {
  CheckResult r;
  std::string why;
  if (!role_check(scene, a, b, &why)) return {false, 0, why};
  if (!start_holds(scene, a, b, &why)) return {false, 1, why};
  auto topo = [&](std::size_t center, const ShapeCells& cells, const char* where) -> bool {
    const auto subs = decompose(scene, center);
    const Subgraph* bad = first_forbidden(subs, cells);
    if (bad == nullptr) return true;
    if (bad->shape == 1) {
      why = "subgraph " + q(scene, center) + "-" + q(scene, bad->support) +
            " has shape 1 (only its support), which '" + a.name + "' does not allow around " +
            where;
    } else {
      why = "subgraph " + q(scene, center) + "-" + q(scene, bad->other) + " has shape " +
            std::to_string(bad->shape) +
            (bad->shape == 3 ? " (" + q(scene, bad->other) + " rests on " + q(scene, center) + ")"
                             : " (" + q(scene, bad->other) + " touches it and rests elsewhere)") +
            ", which '" + a.name + "' does not allow around " + where;
    }
    return false;
  };
  if (!topo(b.main, a.pre_main, "main")) return {false, 2, why};
  const int second = b.second();
  if (a.checks_second() && second != kNone && !scene.is_global_support(second) &&
      !topo(static_cast<std::size_t>(second), a.pre_second,
            a.has_secondary ? "the secondary object" : "the primary object"))
    return {false, 2, why};
  return r;
}

Eigen::Vector3d approach_direction(const Scene& scene, std::size_t object) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < scene.size(); ++j) {
    if (const auto* vs = scene.vectors(object, j)) {
      for (const auto& v : *vs) sum += v;
    }
  }
  if (sum.norm() < 1e-9) return Eigen::Vector3d::UnitZ();
  return -sum.normalized();
}

std::vector<std::string> instantiate_primitives(const Scene& scene, const ActionDef& a,
                                                const Binding& b) {
  const RoleValues roles(scene, b);
  const std::pair<const char*, RoleRef> kSlots[] = {
      {"{main}", RoleRef::kMain},
      {"{primary}", RoleRef::kPrimary},
      {"{secondary}", RoleRef::kSecondary},
      {"{main_support}", RoleRef::kMainSupport},
      {"{primary_support}", RoleRef::kPrimarySupport},
      {"{secondary_support}", RoleRef::kSecondarySupport},
      {"{global}", RoleRef::kGlobal},
  };
  std::vector<std::string> out;
  for (std::string p : a.primitives) {
    for (const auto& [slot, ref] : kSlots) {
      for (auto pos = p.find(slot); pos != std::string::npos; pos = p.find(slot)) {
        const int v = roles.get(ref);
        p.replace(pos, std::string(slot).size(), v == kNone ? "?" : scene.name(v));
      }
    }
    // The approach pose comes from the ESEC vectors when there are any.
    if (scene.has_vectors() &&
        (p.find("T_pregrasp") != std::string::npos || p.find("T_approach") != std::string::npos ||
         p.find("T_push_start") != std::string::npos)) {
      const auto d = approach_direction(scene, b.main);
      char buf[64];
      std::snprintf(buf, sizeof buf, " [approach %.2f %.2f %.2f]", d.x(), d.y(), d.z());
      p += buf;
    }
    out.push_back(p);
  }
  return out;
}

const char* to_string(AffordanceRow::Verdict v) {
  switch (v) {
    case AffordanceRow::Verdict::kAllowed:
      return "allowed";
    case AffordanceRow::Verdict::kNotAllowed:
      return "not allowed";
    case AffordanceRow::Verdict::kNeedsKnowledge:
      return "needs high-level knowledge";
  }
  return "?";
}

std::vector<AffordanceRow> afford_all(const Scene& scene, const Ontology& ontology,
                                      std::size_t main, std::optional<std::size_t> primary,
                                      std::optional<std::size_t> secondary) {
  std::vector<AffordanceRow> rows;
  for (const auto& a : ontology.actions()) {
    AffordanceRow row;
    row.action = &a;
    Binding b;
    b.main = main;
    // Use the given objects for the roles the action has; try every object
    // for a missing second role.
    const bool need_second = a.has_primary || a.has_secondary;
    std::optional<std::size_t> given = a.has_secondary ? secondary : primary;
    if (a.has_primary && !a.has_secondary && !given) given = secondary;  // one extra object given
    if (a.has_secondary && !given) given = primary;
    auto bind = [&](std::size_t other) {
      Binding x = b;
      (a.has_secondary ? x.secondary : x.primary) = static_cast<int>(other);
      return x;
    };
    CheckResult res;
    if (!need_second) {
      res = check_action(scene, a, b);
    } else if (given) {
      b = bind(*given);
      res = check_action(scene, a, b);
    } else {
      CheckResult first_failure;
      bool any = false;
      for (std::size_t j = 0; j < scene.size(); ++j) {
        if (j == main || !scene.present(j)) continue;
        const auto r = check_action(scene, a, bind(j));
        if (r.ok) {
          any = true;
          row.candidates.push_back(scene.name(j));
        } else if (first_failure.ok || r.layer > first_failure.layer) {
          first_failure = r;  // keep the most specific reason (highest layer reached)
        }
      }
      res = any ? CheckResult{} : first_failure;
      if (!any && res.ok) res = {false, 0, "no object can take the second role"};
      if (!any) res.reason = "with every other object: " + res.reason;
    }
    if (!res.ok) {
      row.verdict = AffordanceRow::Verdict::kNotAllowed;
      row.layer = res.layer;
      row.reason = res.reason;
    } else {
      row.verdict = a.knowledge.empty() ? AffordanceRow::Verdict::kAllowed
                                        : AffordanceRow::Verdict::kNeedsKnowledge;
      row.reason = a.knowledge;
      if (!need_second || given) row.primitives = instantiate_primitives(scene, a, b);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace aploop::sec
