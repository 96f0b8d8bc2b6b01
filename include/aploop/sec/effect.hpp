#pragma once
// An action's effect on the whole scene graph, as data (data/sec/effects.json,
// docs/sec.md "Action effects"). The thesis gives only the shapes of the
// subgraphs after an action (postcondition table); a planner needs the full
// new scene, so every action is written down as
//   start:  its first SEM over the roles (the SEC layer of affordance), and
//   events: its keyframes, each changing one or a few touching relations.
// Role expressions are resolved once, on the scene the action starts from, so
// "place main on support(main)" means "put it back where it was".

#include <string>
#include <vector>

#include "aploop/sec/relation.hpp"

namespace aploop::sec {

/// A role expression of an effect definition.
enum class RoleRef {
  kMain,
  kPrimary,
  kSecondary,
  kMainSupport,       ///< support(main)
  kPrimarySupport,    ///< support(primary)
  kSecondarySupport,  ///< support(secondary)
  kMainContent,       ///< content(main): the hidden load
  kGlobal,            ///< the global support (the table)
  kPiece,             ///< the object created by the action's spawn event
};

/// Parses "main", "support(secondary)", ... into `out`; false for anything else.
bool parse_role_ref(const std::string& text, RoleRef& out);
std::string to_string(RoleRef r);
/// Every role name, comma-separated, for "known: ..." in error messages.
std::string role_ref_names();

/// One start constraint (the action's first SEM).
struct StartConstraint {
  enum class Kind {
    kRel,        ///< rel(a, b) == rel
    kSame,       ///< a and b are the same object
    kDiffer,     ///< a and b are not the same object (an unresolved role differs from all)
    kExists,     ///< a resolves to an object
    kMissing,    ///< a resolves to no object
    kKind,       ///< a has the kind flag `kind`
    kNotGlobal,  ///< a is not the global support
  };
  Kind kind = Kind::kRel;
  RoleRef a = RoleRef::kMain;
  RoleRef b = RoleRef::kMain;
  Rel rel = Rel::kN;
  std::string kind_name;
};

/// One keyframe of the action.
struct EffectEvent {
  enum class Op {
    kGrasp,    ///< the hand touches a (one SEC change)
    kRelease,  ///< the hand leaves a (one SEC change)
    kTouch,    ///< a touches b
    kUntouch,  ///< a stops touching b
    kLift,     ///< a stops touching every object but b (if given); it rests on nothing for now
    kPlace,    ///< a touches b and rests on it
    kSpawn,    ///< a new object (role piece) appears touching `touch`, resting on b (if given)
    kAppear,   ///< the absent object a appears on b, resting on it; it is no one's content any more
    kVanish,   ///< a disappears (all relations A) into b, becoming b's content
  };
  Op op = Op::kGrasp;
  RoleRef a = RoleRef::kMain;
  RoleRef b = RoleRef::kMain;
  bool has_b = false;
  std::vector<RoleRef> touch;  ///< kSpawn only.
  std::string name;            ///< kSpawn only: pattern of the new name, "{main}" = main's name.
};

struct Effect {
  std::string doc;  ///< One sentence, printed by the docs and `aploop afford`.
  std::vector<StartConstraint> start;
  std::vector<EffectEvent> events;
  /// Whether any event changes a relation between objects (not only the hand).
  [[nodiscard]] bool changes_objects() const;
  /// A lower bound on the SEC length of one execution: every event changes at
  /// least one touching relation (the start constraints guarantee it).
  [[nodiscard]] int min_sec_length() const { return static_cast<int>(events.size()); }
};

}  // namespace aploop::sec
