#include "aploop/sec/effect.hpp"

#include <array>
#include <string_view>
#include <utility>

namespace aploop::sec {

namespace {
// The one table of role names: parsing, printing and the "known" list of
// error messages all read it, so they cannot disagree.
constexpr std::array<std::pair<RoleRef, std::string_view>, 9> kRoleNames = {{
    {RoleRef::kMain, "main"},
    {RoleRef::kPrimary, "primary"},
    {RoleRef::kSecondary, "secondary"},
    {RoleRef::kMainSupport, "support(main)"},
    {RoleRef::kPrimarySupport, "support(primary)"},
    {RoleRef::kSecondarySupport, "support(secondary)"},
    {RoleRef::kMainContent, "content(main)"},
    {RoleRef::kGlobal, "global"},
    {RoleRef::kPiece, "piece"},
}};
}  // namespace

bool parse_role_ref(const std::string& text, RoleRef& out) {
  for (const auto& [ref, name] : kRoleNames) {
    if (text == name) {
      out = ref;
      return true;
    }
  }
  return false;
}

std::string to_string(RoleRef r) {
  for (const auto& [ref, name] : kRoleNames) {
    if (ref == r) return std::string(name);
  }
  return "?";
}

std::string role_ref_names() {
  std::string names;
  for (const auto& [ref, name] : kRoleNames) names.append(names.empty() ? "" : ", ").append(name);
  return names;
}

bool Effect::changes_objects() const {
  for (const auto& e : events) {
    if (e.op != EffectEvent::Op::kGrasp && e.op != EffectEvent::Op::kRelease) return true;
  }
  return false;
}

}  // namespace aploop::sec
