// libFuzzer target for the rules loader (aploop.rules/1 JSON) against the
// shipped ontology: any byte string either parses into a rule set whose
// recipes all expand, or throws aploop::Error (nesting depth, types, unknown
// names); nothing else is allowed.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "aploop/core/error.hpp"
#include "aploop/sec/ontology.hpp"
#include "aploop/sec/rules.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const aploop::sec::Ontology& ontology = aploop::sec::Ontology::builtin();
  try {
    const auto rules = aploop::sec::RuleSet::parse(
        std::string_view(reinterpret_cast<const char*>(data), size), "fuzz", ontology);
    (void)rules;
  } catch (const aploop::Error&) {
  }
  return 0;
}
