#pragma once
// Internal to aploop_sec: reading the JSON files users give (scenes, rules,
// ontologies) under one set of limits, with nlohmann's exceptions turned
// into aploop::Error naming the file. Not a public header: nlohmann stays
// out of include/.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <string_view>

namespace aploop::sec::detail {

/// Deepest nesting of arrays and objects accepted in an input file. Our
/// formats need 4 levels; a deeper file is hostile or broken, and nlohmann
/// walks values recursively (dump, compare), so a deep one would overflow
/// the stack.
inline constexpr int kMaxJsonDepth = 64;

/// Parses `text`; throws Error("<source>: ...") when it is not JSON or nests
/// deeper than kMaxJsonDepth.
nlohmann::json parse_json_input(std::string_view text, const std::string& source);

/// `j` as a whole number in [lo, hi]; nullopt-free: throws Error("<where>:
/// must be an integer in [lo, hi], got <j>") otherwise (2^32 is not an id).
std::int64_t json_integer(const nlohmann::json& j, std::int64_t lo, std::int64_t hi,
                          const std::string& where);

/// `j` is an object whose keys are all in `allowed` and which holds every
/// key of `required`; throws Error("<where>: unknown key 'k'") otherwise.
void check_keys(const nlohmann::json& j, const std::set<std::string>& allowed,
                const std::string& where, const std::set<std::string>& required = {});

}  // namespace aploop::sec::detail
