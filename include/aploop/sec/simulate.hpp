#pragma once
// Simulation of one action on a scene with its effect definition
// (effect.hpp). The result is the predicted scene and the action's SEC length:
// the number of touching relations its keyframes change, the hand's included
// (grasp and release count one each). Preconditions are *not* checked here
// (affordance.hpp does that); the result is validated in debug builds.

#include <vector>

#include "aploop/sec/binding.hpp"
#include "aploop/sec/ontology.hpp"
#include "aploop/sec/scene.hpp"

namespace aploop::sec {

/// One keyframe of a simulated action: the scene and what the hand touches.
struct SimFrame {
  Scene scene;
  std::vector<std::size_t> hand;  ///< Objects the hand touches in this keyframe.
};

struct Simulation {
  Scene after;
  int sec_length = 0;
  int piece = kNone;             ///< Index of the object the action created, if any.
  std::vector<SimFrame> frames;  ///< Start + one per event; only if requested.
};

/// Applies `action` to `scene`; roles must resolve (check_action first).
/// Throws aploop::Error if a role the effect needs does not exist.
Simulation simulate(const Scene& scene, const ActionDef& action, const Binding& b,
                    bool keep_frames = false);

}  // namespace aploop::sec
