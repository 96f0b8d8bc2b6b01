#pragma once
// The named synthetic worlds of `aploop sim`, each a scene of textured
// primitives plus the designed flight through it (spec vo.md, issue 3):
// - urban-canyon: a street of building facades with far towers, ~400 m with
//   three turns and height changes between 4 and 8 m, ~5 m/s.
// - indoor: a furnished room; a 3 m diameter circle flown exactly 3 times
//   (28.27 m), heading along the path.
// - office: a figure-of-eight (lemniscate of Gerono) around two pillars with
//   a desk island under the crossing, take-off and landing at the start,
//   19.4 m in 38.4 s.
// - line, liftoff, square-heading, square-fixed, circle-heading,
//   circle-fixed: the thesis's six tracked flights (2 m line in x-y, 1.5 m
//   lift-off, 2 m square and 2 m diameter circle with heading along the path
//   or fixed), in the indoor room.
// The `short` preset keeps the scene and the start of the flight (3 s after
// a 0.2 s hover) for tests; `full` flies the whole design.

#include <string>
#include <vector>

#include "aploop/sim/flight_trajectory.hpp"
#include "aploop/sim/scene.hpp"

namespace aploop::sim {

enum class Preset { kShort, kFull };
Preset parse_preset(const std::string& name);  ///< "short" or "full"

struct SceneSpec {
  std::string name;
  std::string description;
  Scene scene;
  PathDesign design;
  double duration = 0.0;                  ///< Flight time of the preset [s].
  double design_length_m = 0.0;           ///< Length of the full designed path [m].
  double design_duration = 0.0;           ///< Duration of the full design [s].
  bool used_procedural_fallback = false;  ///< A photo texture was missing.
};

std::vector<std::string> scene_names();

/// Builds a named scene. `seed` drives the small flight perturbations (the
/// wobble of a real quadcopter; 0 = the exact design); the scene geometry
/// itself is fixed. With `with_world` false only the flight is built (no
/// objects, no textures): for trajectory and IMU work.
SceneSpec make_scene(const std::string& name, Preset preset, unsigned seed = 1,
                     bool with_world = true);

}  // namespace aploop::sim
