// libFuzzer target for the ontology loader: the input is split at its first
// NUL byte into ontology.json and effects.json; either they parse into an
// ontology or aploop::Error is thrown (nlohmann exceptions, deep nesting and
// out-of-range numbers included); nothing else is allowed.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "aploop/core/error.hpp"
#include "aploop/sec/ontology.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto cut = text.find('\0');
  const std::string_view ontology = text.substr(0, cut);
  const std::string_view effects = cut == std::string_view::npos ? "" : text.substr(cut + 1);
  try {
    const auto ont = aploop::sec::Ontology::parse(ontology, "ontology", effects, "effects");
    (void)ont;
  } catch (const aploop::Error&) {
  }
  return 0;
}
