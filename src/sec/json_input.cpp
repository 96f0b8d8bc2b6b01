#include "json_input.hpp"

#include "aploop/core/error.hpp"
#include "aploop/core/text.hpp"

namespace aploop::sec::detail {

nlohmann::json parse_json_input(std::string_view text, const std::string& source) {
  using nlohmann::json;
  // The callback sees the depth of every value as it is read, so a deep file
  // is refused before it is built (and before anything recurses into it).
  const json::parser_callback_t limit_depth = [&](int depth, json::parse_event_t event,
                                                  json& /*parsed*/) {
    if ((event == json::parse_event_t::object_start || event == json::parse_event_t::array_start) &&
        depth >= kMaxJsonDepth) {
      throw Error(source + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                  " levels of arrays and objects");
    }
    return true;
  };
  try {
    return json::parse(text, limit_depth);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for number overflow
    // nlohmann's message names the byte and escapes control characters.
    throw Error(source + ": malformed JSON: " + std::string(e.what()));
  }
}

std::int64_t json_integer(const nlohmann::json& j, std::int64_t lo, std::int64_t hi,
                          const std::string& where) {
  bool ok = false;
  std::int64_t v = 0;
  if (j.is_number_unsigned()) {
    const auto u = j.get<std::uint64_t>();
    ok = u <= static_cast<std::uint64_t>(hi);
    v = static_cast<std::int64_t>(u);
  } else if (j.is_number_integer()) {
    v = j.get<std::int64_t>();
    ok = true;
  }
  ok = ok && v >= lo && v <= hi;
  require(ok, [&] {
    return where + ": must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
           "], got " + printable(j.dump());
  });
  return v;
}

void check_keys(const nlohmann::json& j, const std::set<std::string>& allowed,
                const std::string& where, const std::set<std::string>& required) {
  require(j.is_object(), where + ": must be a JSON object");
  for (const auto& [key, value] : j.items()) {
    require(allowed.count(key) > 0, where + ": unknown key '" + key + "'");
  }
  for (const auto& key : required) {
    require(j.contains(key), where + ": missing '" + key + "'");
  }
}

}  // namespace aploop::sec::detail
