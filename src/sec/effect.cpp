#include "aploop/sec/effect.hpp"

namespace aploop::sec {

bool parse_role_ref(const std::string& text, RoleRef& out) {
  static const std::pair<const char*, RoleRef> kNames[] = {
      {"main", RoleRef::kMain},
      {"primary", RoleRef::kPrimary},
      {"secondary", RoleRef::kSecondary},
      {"support(main)", RoleRef::kMainSupport},
      {"support(primary)", RoleRef::kPrimarySupport},
      {"support(secondary)", RoleRef::kSecondarySupport},
      {"content(main)", RoleRef::kMainContent},
      {"global", RoleRef::kGlobal},
      {"piece", RoleRef::kPiece},
  };
  for (const auto& [name, ref] : kNames) {
    if (text == name) {
      out = ref;
      return true;
    }
  }
  return false;
}

std::string to_string(RoleRef r) {
  switch (r) {
    case RoleRef::kMain:
      return "main";
    case RoleRef::kPrimary:
      return "primary";
    case RoleRef::kSecondary:
      return "secondary";
    case RoleRef::kMainSupport:
      return "support(main)";
    case RoleRef::kPrimarySupport:
      return "support(primary)";
    case RoleRef::kSecondarySupport:
      return "support(secondary)";
    case RoleRef::kMainContent:
      return "content(main)";
    case RoleRef::kGlobal:
      return "global";
    case RoleRef::kPiece:
      return "piece";
  }
  return "?";
}

bool Effect::changes_objects() const {
  for (const auto& e : events) {
    if (e.op != EffectEvent::Op::kGrasp && e.op != EffectEvent::Op::kRelease) return true;
  }
  return false;
}

}  // namespace aploop::sec
