#pragma once
// The tabletop world file, "format": "aploop.tabletop/1" (docs/tabletop.md):
//   {"format": "aploop.tabletop/1", "name": "geo1", "comment": "...",
//    "table": {"name": "table", "kind": "support", "size": [1.2, 0.8, 0.03]},
//    "objects": [
//      {"name": "red apple", "kind": "fruit",
//       "shape": {"type": "sphere", "radius": 0.04},
//       "pose": {"position": [0.1, 0.0, 0.04], "rpy_deg": [0, 0, 30]}}, ...]}
// A pose's rotation is either "rpy_deg": [roll, pitch, yaw] (R = Rz(yaw)
// Ry(pitch) Rx(roll)) or "quaternion": [w, x, y, z] (unit length within
// 1e-6); neither = identity. Every key is checked: unknown keys, missing
// ones, wrong types and bad values are errors naming file, object and field.

#include <filesystem>
#include <string>
#include <string_view>

#include "aploop/sim/tabletop_world.hpp"

namespace aploop::sim {

inline constexpr const char* kTabletopFormat = "aploop.tabletop/1";
/// /1 plus an object's optional "content" (particles in a container); read
/// both, written as /2 only when some object has a content.
inline constexpr const char* kTabletopFormat2 = "aploop.tabletop/2";

/// Parses a world file's text; `where` (the file name) starts every error
/// message. The result passes TabletopWorld::validate().
TabletopWorld parse_tabletop_world(std::string_view text, const std::string& where);
/// Reads and parses a world file.
TabletopWorld read_tabletop_world(const std::filesystem::path& path);
/// The world as JSON text (poses as position + quaternion, shortest
/// round-trip numbers): parse_tabletop_world(to_json(w)) gives w back.
std::string tabletop_world_to_json(const TabletopWorld& world);

}  // namespace aploop::sim
