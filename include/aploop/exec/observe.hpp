#pragma once
// Perception in the loop, `contacts` mode: the scene the simulator is in, as
// the planner's SEM (aploop.scene/1), from the contact list and the poses.
//
//  - touching: a contact pair closer than PhysicsOptions::contact_margin;
//  - support: among the objects an object touches, the one it rests on: the
//    contact normal from the lower object to it points up (normal·up ≥
//    min_support_cosine), the best-aligned one wins; the global support
//    (table) otherwise when it touches it; an object held in the hand and
//    touching nothing below rests on nothing, which a planner's scene cannot
//    say (its scenes have no hand): it is listed in `unsupported` and the
//    scene is only valid for planning once that list is empty (at rest);
//  - contents (the sauce in a bottle, particles in the simulator): the
//    planner's content appears when it is poured out. Mapped explicitly, as
//    pour's effect says (the content appears on the secondary and rests on
//    it): hidden while content_hidden of its particles are still inside its
//    container; then touching each holder of content_touch of them and
//    resting on the holder of the most, N to everything else;
//  - pieces: a body cut off a reference object (PhysicsBody::piece_of) and
//    not in the reference joins the scene under its name, with a new id and
//    the kinds of the object it was cut from, as the planner's spawn does;
//  - absent: an object below the table top by more than `fallen_depth`
//    (fallen off the table) or farther than `reach` from the arm base.

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/exec/physics_world.hpp"
#include "aploop/sec/scene.hpp"

namespace aploop::exec {

struct ObserveOptions {
  double min_support_cosine = 0.7;  ///< contact normal within ~45° of up
  double fallen_depth = 0.05;       ///< below the table top by this: fallen off [m]
  /// A content (particles) stays hidden in its container while at least this
  /// fraction of its particles is inside the container's inner shell.
  double content_hidden = 0.5;
  /// A content that has appeared touches every object holding at least this
  /// fraction of its particles (inside its inner shell; the table: lying on
  /// it outside any container) and rests on the one holding the most.
  double content_touch = 0.1;
  std::string validate(std::string_view owner = "observe") const;
};

struct Observation {
  sec::Scene scene;
  std::vector<std::string> held;            ///< objects touching the hand
  std::vector<std::string> unsupported;     ///< present objects resting on nothing
  std::vector<ContactPair> contacts;        ///< the raw pairs, hand and arm included
  std::vector<std::string> arm_collisions;  ///< objects touching an arm link (not the hand)
  /// Per content: the fraction of its particles inside each holder's inner
  /// shell ("table": on the table outside any container).
  std::vector<std::pair<std::string, std::vector<std::pair<std::string, double>>>> contents;
  /// Every present object rests on something: the scene satisfies the
  /// planner's invariants and can be compared with a prediction.
  [[nodiscard]] bool at_rest() const { return unsupported.empty(); }
};

/// The observed scene, with the objects, ids and kinds of `reference` (the
/// scene the run started from, or the last observation); every present object
/// of `reference` must be a body of the world, and its global support the
/// table body. Objects of `reference` that are absent (hidden contents) stay
/// absent unless the world has a body of that name.
/// Fraction of the particles of `content` inside the inner shell of `holder`
/// (PhysicsBody::cavity); 0 when the world has no such particles.
double content_fraction_in(const PhysicsWorld& world, std::string_view content,
                           std::string_view holder);

/// Pieces cut off a present object of `scene` (bodies with piece_of) that
/// it does not hold yet join it under their own name, as the planner's
/// spawn makes them: a new id, the kinds and properties of the object they
/// were cut from; `present` says whether each is seen.
void add_pieces(const PhysicsWorld& world, sec::Scene& scene,
                const std::function<bool(const std::string&)>& present);

Observation observe_contacts(const PhysicsWorld& world, const sec::Scene& reference,
                             const ObserveOptions& options = {});

}  // namespace aploop::exec
