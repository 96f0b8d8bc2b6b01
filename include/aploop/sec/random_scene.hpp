#pragma once
// Seeded random tabletop scenes for property tests and benchmarks: a table,
// objects on it, towers (objects resting on objects) and side contacts
// between objects that share a support.

#include <cstdint>
#include <string>
#include <string_view>

#include "aploop/sec/scene.hpp"

namespace aploop::sec {

struct TabletopOptions {
  std::size_t objects = 10;           ///< Including the table; >= 2.
  double stack_probability = 0.35;    ///< Chance that an object rests on another object.
  double contact_probability = 0.15;  ///< Chance that two objects on one support touch.
  double content_probability = 0.0;   ///< Chance that an object hides a (absent) content.
  [[nodiscard]] std::string validate(std::string_view owner = "tabletop") const;
};

/// A valid random scene (validate() passes); ids 0..n-1, object 0 the table.
Scene random_tabletop(const TabletopOptions& options, std::uint32_t seed);

/// A benchmark problem with a known plan length: "put on top" main → secondary
/// where main carries a tower of `main_tower` objects and the secondary one of
/// `secondary_tower`, so exactly main_tower + secondary_tower + 1 actions are
/// needed (each tower object to the table, then the target); the other objects
/// are scattered at random and never on those two towers.
struct TowerProblem {
  Scene scene;
  std::string main, secondary;
  int actions = 0;
};
TowerProblem tower_problem(std::size_t objects, int main_tower, int secondary_tower,
                           std::uint32_t seed, double contact_probability = 0.15);

}  // namespace aploop::sec
