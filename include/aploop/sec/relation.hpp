#pragma once
// The three touching relations of a Semantic Event Matrix (spec sec.md, "SEM"):
// T touching, N not touching, A absent (the object is not in the scene, e.g.
// the second half of a cucumber before the cut or the sauce inside a bottle).

#include <cstdint>
#include <optional>

namespace aploop::sec {

enum class Rel : std::uint8_t { kN = 0, kT = 1, kA = 2 };

/// 'T', 'N' or 'A'.
char to_char(Rel r);

/// Parses 'T', 'N' or 'A' (upper case only, as printed).
std::optional<Rel> rel_from_char(char c);

/// A relation change counts towards the SEC length when the touching status
/// changes (T→N, N→T, A→T, T→A); N↔A is an appearance without contact and is
/// not a change of a *touching* relation (spec: "total number of changed
/// touching relations").
inline bool touching_changed(Rel before, Rel after) {
  return (before == Rel::kT) != (after == Rel::kT);
}

}  // namespace aploop::sec
