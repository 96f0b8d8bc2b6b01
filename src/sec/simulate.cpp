#include "aploop/sec/simulate.hpp"

#include <algorithm>
#include <cassert>

#include "aploop/core/error.hpp"

namespace aploop::sec {
namespace {

std::string piece_name(const Scene& scene, const std::string& pattern, std::size_t main) {
  std::string base = pattern;
  const auto pos = base.find("{main}");
  if (pos != std::string::npos) base.replace(pos, 6, scene.name(main));
  if (!scene.find(base)) return base;
  for (int k = 2;; ++k) {
    const std::string candidate = base + " " + std::to_string(k);
    if (!scene.find(candidate)) return candidate;
  }
}

int next_id(const Scene& scene) {
  int id = 0;
  for (std::size_t i = 0; i < scene.size(); ++i) id = std::max(id, scene.object(i).id + 1);
  return id;
}

}  // namespace

Simulation simulate(const Scene& scene, const ActionDef& action, const Binding& b,
                    bool keep_frames) {
  Simulation sim;
  sim.after = scene;
  Scene& s = sim.after;
  RoleValues roles(scene, b);
  std::vector<std::size_t> hand;
  if (keep_frames) sim.frames.push_back({s, hand});

  auto need = [&](RoleRef r) -> std::size_t {
    const int v = roles.get(r);
    // Build the message only on failure: this runs for every simulated step.
    if (v == kNone)
      throw Error("action '" + action.name + "': role '" + to_string(r) +
                  "' has no object in this scene");
    return static_cast<std::size_t>(v);
  };
  auto set_rel = [&](std::size_t i, std::size_t j, Rel r) {
    if (touching_changed(s.rel(i, j), r)) ++sim.sec_length;
    s.set_rel(i, j, r);
  };

  for (const auto& e : action.effect.events) {
    using Op = EffectEvent::Op;
    switch (e.op) {
      case Op::kGrasp: {
        hand.push_back(need(e.a));
        ++sim.sec_length;
        break;
      }
      case Op::kRelease: {
        const auto a = need(e.a);
        hand.erase(std::remove(hand.begin(), hand.end(), a), hand.end());
        ++sim.sec_length;
        break;
      }
      case Op::kTouch:
        set_rel(need(e.a), need(e.b), Rel::kT);
        break;
      case Op::kUntouch:
        set_rel(need(e.a), need(e.b), Rel::kN);
        break;
      case Op::kLift: {
        const auto a = need(e.a);
        const int keep = e.has_b ? roles.get(e.b) : kNone;
        for (std::size_t j = 0; j < s.size(); ++j) {
          if (j != a && static_cast<int>(j) != keep && s.touching(a, j)) set_rel(a, j, Rel::kN);
        }
        s.set_support(a, kNone);
        break;
      }
      case Op::kPlace: {
        const auto a = need(e.a);
        const auto on = need(e.b);
        set_rel(a, on, Rel::kT);
        s.set_support(a, static_cast<int>(on));
        break;
      }
      case Op::kSpawn: {
        const auto main = need(RoleRef::kMain);
        ObjectInfo info;
        info.id = next_id(s);
        info.name = piece_name(s, e.name, main);
        info.kinds = s.object(main).kinds;
        info.properties = s.object(main).properties;
        info.origin = static_cast<int>(main);
        const auto p = s.add_object(std::move(info), false);
        s.set_present(p, true);  // A→N towards all present: not a touching change.
        for (const auto r : e.touch) set_rel(p, need(r), Rel::kT);
        if (e.has_b) s.set_support(p, static_cast<int>(need(e.b)));
        roles.set(RoleRef::kPiece, static_cast<int>(p));
        sim.piece = static_cast<int>(p);
        break;
      }
      case Op::kAppear: {
        const auto a = need(e.a);
        const auto on = need(e.b);
        if (const auto c = s.container_of(a)) s.set_content(*c, kNone);
        s.set_present(a, true);
        set_rel(a, on, Rel::kT);
        s.set_support(a, static_cast<int>(on));
        break;
      }
      case Op::kVanish: {
        const auto a = need(e.a);
        const auto into = need(e.b);
        for (std::size_t j = 0; j < s.size(); ++j) {
          if (j != a && touching_changed(s.rel(a, j), Rel::kA)) ++sim.sec_length;
        }
        s.set_content(a, kNone);  // whatever a hid is lost with it
        s.set_present(a, false);
        s.set_content(into, static_cast<int>(a));
        break;
      }
    }
    if (keep_frames) sim.frames.push_back({s, hand});
  }
#ifndef NDEBUG
  s.validate("simulate '" + action.name + "'");
#endif
  return sim;
}

}  // namespace aploop::sec
