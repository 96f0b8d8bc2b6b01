#pragma once
// One scene: the Semantic Event Matrix (SEM) of the spec (sec.md) plus the
// support information (which object rests on which), hidden contents (the
// sauce inside the bottle) and optional ESEC pose vectors.
//
// Invariants (checked by validate(), enforced by every loader):
//  - the relation matrix is symmetric; ids and names are unique;
//  - an absent object has A towards every other object, no support and no
//    content; two present objects are T or N, never A;
//  - every present object except a global support rests on exactly one
//    support it touches (hanging structures are out of scope, spec "Setting");
//    a global support rests on nothing; support chains have no cycles;
//  - a content (hidden object) is absent and belongs to one present object;
//  - ESEC vectors exist only between present objects, at most kMaxEsecVectors
//    per ordered pair, each of length 1.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "aploop/sec/object.hpp"
#include "aploop/sec/relation.hpp"

namespace aploop::sec {

/// "No object" for support and content slots.
inline constexpr int kNone = -1;
/// Most objects a scene file may hold (docs/sec.md, "Limits"): an expanded
/// scene has about 3 n^2 successors of n^2 relation cells each, so one
/// expansion at n = 64 takes 0.7 s and 200 MB, at n = 256 some 12 GB;
/// tabletop scenes have tens of objects.
inline constexpr std::size_t kMaxSceneObjects = 64;
/// k ≤ 8 in the thesis's experiments (spec "Enriched SEC").
inline constexpr std::size_t kMaxEsecVectors = 8;

class Scene {
 public:
  Scene() = default;

  /// Appends an object; a present object starts N towards every present
  /// object, an absent one A towards all. Returns its index.
  std::size_t add_object(ObjectInfo info, bool present = true);

  [[nodiscard]] std::size_t size() const { return slots_.size(); }
  [[nodiscard]] const ObjectInfo& object(std::size_t i) const {
    return i < objects_->size() ? (*objects_)[i] : extra_[i - objects_->size()];
  }
  [[nodiscard]] const std::string& name(std::size_t i) const { return object(i).name; }
  /// Index of the object with this name.
  [[nodiscard]] std::optional<std::size_t> find(std::string_view name) const;
  /// Index of the object with this id.
  [[nodiscard]] std::optional<std::size_t> find_id(int id) const;

  [[nodiscard]] Rel rel(std::size_t i, std::size_t j) const { return rel_[i * size() + j]; }
  [[nodiscard]] bool touching(std::size_t i, std::size_t j) const { return rel(i, j) == Rel::kT; }
  /// Sets (i, j) and (j, i). Callers keep the invariants (validate() checks).
  void set_rel(std::size_t i, std::size_t j, Rel r);

  [[nodiscard]] bool present(std::size_t i) const { return slots_[i].present != 0; }
  /// Making an object absent sets A towards all and clears its support;
  /// making it present sets N towards every present object.
  void set_present(std::size_t i, bool present);

  [[nodiscard]] int support(std::size_t i) const { return slots_[i].support; }
  void set_support(std::size_t i, int s) { slots_[i].support = s; }
  [[nodiscard]] int content(std::size_t i) const { return slots_[i].content; }
  void set_content(std::size_t i, int c) { slots_[i].content = c; }
  /// Cached at add_object: the planner asks this millions of times.
  [[nodiscard]] bool is_global_support(std::size_t i) const { return slots_[i].global != 0; }

  /// Present objects touching i, in index order.
  [[nodiscard]] std::vector<std::size_t> touching_objects(std::size_t i) const;
  /// Is `above` resting, directly or through a chain of supports, on `below`?
  [[nodiscard]] bool rests_on(std::size_t above, std::size_t below) const;
  /// The object whose content is i, if any.
  [[nodiscard]] std::optional<std::size_t> container_of(std::size_t i) const;

  /// ESEC vectors: directions from i toward j in which i is blocked by j.
  [[nodiscard]] const std::vector<Eigen::Vector3d>* vectors(std::size_t i, std::size_t j) const;
  void set_vectors(std::size_t i, std::size_t j, std::vector<Eigen::Vector3d> v);
  [[nodiscard]] bool has_vectors() const { return !esec_.empty(); }
  void clear_vectors() { esec_.clear(); }

  /// Checks every invariant above; throws aploop::Error "<where>: <object>: <problem>".
  void validate(const std::string& where) const;

  /// Hash and equality of the symbolic state (relations, supports, contents,
  /// presence, object count); names and ESEC vectors are not part of it.
  [[nodiscard]] std::uint64_t state_hash() const;
  [[nodiscard]] bool same_state(const Scene& other) const;

 private:
  /// Objects shared by all copies of a scene (the planner copies scenes for
  /// every successor); objects added once the table is shared (cut pieces)
  /// live in extra_, so a spawn never copies the whole table.
  std::shared_ptr<std::vector<ObjectInfo>> objects_ = std::make_shared<std::vector<ObjectInfo>>();
  std::vector<ObjectInfo> extra_;
  std::vector<Rel>
      rel_;  ///< Row-major size()×size(); the diagonal is unused (ids live in objects).
  /// Per-object state in one array (one allocation per scene copy; no
  /// implicit padding, so it can be hashed and compared as bytes).
  struct Slot {
    std::int32_t support = kNone;
    std::int32_t content = kNone;
    std::uint8_t present = 0;
    std::uint8_t global = 0;  ///< object(i).is_global_support(), cached.
    std::uint16_t unused = 0;
    bool operator==(const Slot&) const = default;
  };
  static_assert(sizeof(Slot) == 12);
  std::vector<Slot> slots_;
  std::map<std::pair<std::size_t, std::size_t>, std::vector<Eigen::Vector3d>> esec_;
};

}  // namespace aploop::sec
