#pragma once
// The versioned JSON scene format "aploop.scene/1" (docs/sec.md):
//   {"format": "aploop.scene/1",
//    "objects": [{"id": 0, "name": "table", "kinds": ["support"]},
//                {"id": 1, "name": "apple", "on": "table"},
//                {"id": 2, "name": "sauce", "absent": true}, ...],
//    "sem": ["0 T", "T 1"],                 // SEM rows, ids on the diagonal
//    "touching": [["table", "apple"]],      // or: the touching pairs (rest N)
//    "esec": [{"from": "table", "to": "apple", "vectors": [[0, 0, 1]]}]}
// Objects are referred to by name or by id. Unknown keys are errors, so a
// typo never silently drops information.

#include <filesystem>
#include <string>
#include <string_view>

#include "aploop/sec/scene.hpp"

namespace aploop::sec {

inline constexpr std::string_view kSceneFormat = "aploop.scene/1";

/// Parses and validates a scene; errors are one line "<source>: <problem>".
Scene parse_scene(std::string_view text, const std::string& source);

/// Reads a scene file; errors name the file.
Scene load_scene(const std::filesystem::path& path);

/// The scene as "aploop.scene/1" JSON (SEM rows form), pretty-printed.
std::string scene_to_json(const Scene& scene);

/// One SEM row as printed in the spec: "0 T T N" (the diagonal holds the id).
std::string sem_row(const Scene& scene, std::size_t i);

}  // namespace aploop::sec
