#pragma once
// Seeded faults for the execution loop (issue 11, "Faults"), each with a rate
// per step (per executed action):
//   slip      the grasped object leaves the fingers during transport
//   push      someone pushes a random object on the table after the action
//   dropout   one observation misses a present object
//   spurious  one observation reports a contact that is not there
//   cut-miss  the knife's stroke passes beside the object (per cut)
//   cut-fail  the blade passes through but the object does not come apart
//             (per cut; the issue's "a cut that does not separate")
// slip also strikes the container during a pour (the fingers open partway
// through the tilt) and the knife on its way to the cut (a dropped knife).
// Same seed, same faults: a run is reproducible.

#include <cstdint>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/exec/observe.hpp"
#include "aploop/exec/physics_world.hpp"

namespace aploop::exec {

struct FaultRates {
  double slip = 0.0;
  double push = 0.0;
  double dropout = 0.0;
  double spurious = 0.0;
  double cut_miss = 0.0;
  double cut_fail = 0.0;
  [[nodiscard]] bool any() const {
    return slip + push + dropout + spurious + cut_miss + cut_fail > 0.0;
  }
  std::string validate(std::string_view owner = "faults") const;
};

/// Parses "slip=0.2,push=0.1" (names above, "all=R" sets every rate); Error
/// naming the entry on an unknown name, a malformed or out-of-range rate.
FaultRates parse_faults(std::string_view text);
/// "slip=0.2,push=0.1" (non-zero rates only; "none").
std::string to_string(const FaultRates& rates);

/// How many faults of each kind struck in a run: drawn and applied (a slip
/// counts when the object did leave the fingers; a knife drop is a slip of
/// the knife on its way to the cut, counted in both).
struct FaultCounts {
  int slip = 0;
  int knife_drop = 0;
  int push = 0;
  int dropout = 0;
  int spurious = 0;
  int cut_miss = 0;
  int cut_fail = 0;
  [[nodiscard]] int total() const { return slip + push + dropout + spurious + cut_miss + cut_fail; }
  FaultCounts& operator+=(const FaultCounts& o);
};
/// "slip 2, push 1" (non-zero counts only; "none").
std::string to_string(const FaultCounts& counts);

struct CutFault {
  bool miss = false;  ///< the stroke passes beside the object
  bool fail = false;  ///< the object does not come apart
};

class FaultInjector {
 public:
  FaultInjector(const FaultRates& rates, std::uint64_t seed);

  /// Where in the transport the grasp opens (fraction of it), or a negative
  /// value for no slip in this action.
  double draw_slip();
  /// The faults of one cut (drawn only for cut steps, so the other actions'
  /// draws stay as they were).
  CutFault draw_cut();
  /// Maybe pushes one free object with a horizontal velocity; returns what
  /// was done ("" for nothing).
  std::string maybe_push(PhysicsWorld& world);
  /// Maybe corrupts one observation (dropout, spurious contact); returns what
  /// was done ("" for nothing).
  std::string corrupt(Observation& observation);

  /// The faults that struck so far; push, dropout and spurious are counted
  /// here, the ones only the executor sees strike (slip, cut) by it.
  FaultCounts& struck() { return struck_; }

 private:
  bool draw(double rate);
  FaultRates rates_;
  std::mt19937_64 rng_;
  FaultCounts struck_;
};

}  // namespace aploop::exec
