// libFuzzer target for the CSV reader: any byte string either parses into a
// consistent table (finite values, one line number and one raw cell per
// value) or throws aploop::Error; nothing else is allowed.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "aploop/core/csv.hpp"
#include "aploop/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto table =
        aploop::parse_csv(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz");
    for (const auto& column : table.columns) {
      if (column.size() != table.rows()) __builtin_trap();
      for (const double v : column) {
        if (!std::isfinite(v)) __builtin_trap();  // NaN, Inf and overflow are refused
      }
    }
    if (table.line_of_row.size() != table.rows()) __builtin_trap();
    for (const auto& row : table.raw) {
      if (row.size() != table.cols()) __builtin_trap();
    }
  } catch (const aploop::Error&) {
  }
  return 0;
}
