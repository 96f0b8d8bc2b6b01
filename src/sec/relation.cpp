#include "aploop/sec/relation.hpp"

#include "aploop/sec/object.hpp"

namespace aploop::sec {

char to_char(Rel r) {
  switch (r) {
    case Rel::kT:
      return 'T';
    case Rel::kN:
      return 'N';
    case Rel::kA:
      return 'A';
  }
  return '?';
}

std::optional<Rel> rel_from_char(char c) {
  switch (c) {
    case 'T':
      return Rel::kT;
    case 'N':
      return Rel::kN;
    case 'A':
      return Rel::kA;
    default:
      return std::nullopt;
  }
}

bool ObjectInfo::has_kind(std::string_view kind) const {
  for (const auto& k : kinds) {
    if (k == kind) return true;
  }
  return false;
}

}  // namespace aploop::sec
