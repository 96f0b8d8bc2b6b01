#pragma once
// The objects an action is applied to (its roles), and the resolution of the
// role expressions of its effect definition on a given scene.

#include <array>
#include <cstddef>
#include <string>

#include "aploop/sec/effect.hpp"
#include "aploop/sec/scene.hpp"

namespace aploop::sec {

struct Binding {
  std::size_t main = 0;
  int primary = kNone;
  int secondary = kNone;
  /// The object the "second" table columns refer to: secondary, else primary.
  [[nodiscard]] int second() const { return secondary != kNone ? secondary : primary; }
  bool operator==(const Binding&) const = default;
};

/// Every role expression resolved on one scene (kNone where undefined).
class RoleValues {
 public:
  RoleValues(const Scene& scene, const Binding& b);
  [[nodiscard]] int get(RoleRef r) const { return v_[static_cast<std::size_t>(r)]; }
  void set(RoleRef r, int value) { v_[static_cast<std::size_t>(r)] = value; }

 private:
  std::array<int, 9> v_{};
};

/// Index of the first present global support, or kNone.
int global_support(const Scene& scene);

}  // namespace aploop::sec
