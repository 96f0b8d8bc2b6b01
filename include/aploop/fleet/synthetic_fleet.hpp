#pragma once
// The fleet scenario of the merge benchmark and of `aploop fleet replay`
// (issue 13): three robots (two WheelPi at 0.3 m, one FlyPi at 0.8 m) on
// different but overlapping paths in the office or indoor world, with
// synthetic keyframes (synthetic_keyframes.hpp), random odometry frames and
// scales per robot and seed, and optionally one similar-looking room per
// non-reference robot. One seed gives the same robots wherever it is made,
// so separate processes can each publish one robot of the same run.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "aploop/fleet/keyframe.hpp"
#include "aploop/fleet/sim3.hpp"
#include "aploop/fleet/synthetic_keyframes.hpp"
#include "aploop/sim/flight_trajectory.hpp"
#include "aploop/sim/scene_catalog.hpp"

namespace aploop::fleet {

struct FleetPlan {
  std::string robot;
  sim::PathDesign path;
  double t0 = 0, t1 = 0;  ///< [s] when the robot starts and stops.
};

/// The three robots' paths in `world` ("office" or "indoor"; throws Error
/// otherwise). The second robot joins after 4 s, the FlyPi after 10 s.
[[nodiscard]] std::vector<FleetPlan> fleet_plans(const std::string& world, double duration);

struct SyntheticWorld {
  std::string name;
  sim::SceneSpec spec;
  Landmarks landmarks;
};
[[nodiscard]] SyntheticWorld make_synthetic_world(const std::string& world);

struct SyntheticFleetRobot {
  SyntheticRobot robot;  ///< Its truth: T_world_odom, keyframe poses, aliases.
  std::vector<Keyframe> keyframes;
  double start = 0;      ///< [s]
  double travelled = 0;  ///< [m] along its keyframes.
};

/// The robots of one seeded run; `session` is every robot's session id.
/// With `only` set, the other robots get their truth but no keyframes (a
/// process that publishes one robot need not compute the others').
[[nodiscard]] std::vector<SyntheticFleetRobot> synthetic_fleet(const SyntheticWorld& world,
                                                               unsigned seed, bool distractors,
                                                               double duration,
                                                               std::uint64_t session = 1,
                                                               const std::string& only = "");

}  // namespace aploop::fleet
