#include "aploop/fleet/qos.hpp"

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::fleet {

Qos Qos::profile(std::string_view name) {
  if (name == "default") return defaults();
  if (name == "sensor_data") return sensor_data();
  throw Error("qos: unknown profile '" + std::string(name) + "' (known: default, sensor_data)");
}

bool Qos::compatible(const Qos& offered, const Qos& requested) {
  return offered.reliability >= requested.reliability && offered.durability >= requested.durability;
}

std::string Qos::validate(std::string_view owner) const {
  Validator v(owner);
  // DDS allows up to 2^31 - 1; a history deeper than 10^6 samples is a typo.
  v.check(depth >= 1 && depth <= 1000000, "depth", depth, "in [1, 1000000]");
  return v.message();
}

std::string Qos::describe() const {
  return std::string(reliability == Reliability::kReliable ? "reliable" : "best-effort") +
         ", keep-last " + std::to_string(depth) + ", " +
         (durability == Durability::kVolatile ? "volatile" : "transient-local");
}

}  // namespace aploop::fleet
