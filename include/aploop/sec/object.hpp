#pragma once
// A recognised object of a scene: id, name, kind flags and free properties.
// Kinds are plain strings; the planner itself knows only one of them, the
// global support ("support", the table: always below everything, never moved).
// High-level rules refer to others ("cutting board", "liquid", "container").

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace aploop::sec {

/// Kind flag of the global support (the table).
inline constexpr std::string_view kGlobalSupportKind = "support";

struct ObjectInfo {
  int id = 0;                                     ///< Unique within a scene; on the SEM diagonal.
  std::string name;                               ///< Unique within a scene; used on the CLI.
  std::vector<std::string> kinds;                 ///< Kind flags, e.g. "support", "liquid".
  std::map<std::string, std::string> properties;  ///< Optional free-form properties.
  int origin = -1;  ///< Index of the object this one was split from (cut piece); -1 if original.

  [[nodiscard]] bool has_kind(std::string_view kind) const;
  [[nodiscard]] bool is_global_support() const { return has_kind(kGlobalSupportKind); }
};

}  // namespace aploop::sec
