#pragma once
// What several sec tests share: where the shipped planning scenarios are,
// and how a test names an action's binding by object names.

#include <string>

#include "aploop/sec/binding.hpp"
#include "aploop/sec/scene.hpp"

namespace aploop::sec::test {

inline const std::string kScenarioDir = std::string(APLOOP_SOURCE_DIR) + "/data/scenarios/";

// `second` fills the binding's primary slot instead of its secondary one
// when `primary` is set.
inline Binding bind(const Scene& s, const std::string& main, const std::string& second = "",
                    bool primary = false) {
  Binding b;
  b.main = *s.find(main);
  if (!second.empty()) (primary ? b.primary : b.secondary) = static_cast<int>(*s.find(second));
  return b;
}

}  // namespace aploop::sec::test
