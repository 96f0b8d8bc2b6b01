#pragma once
// Strict numeric CSV for sensor logs (IMU, range, GPS). Every cell must be a
// finite number; every row must have as many cells as the first. The first
// line is a header when it starts with '#' (EuRoC style) or holds a cell that
// is not a number. Later lines starting with '#' and blank lines are skipped.
// Cells keep their original text too, so columns that are passed through
// (19-digit nanosecond timestamps exceed double precision) stay exact.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/core/text.hpp"

namespace aploop {

struct CsvTable {
  std::vector<std::string> header;            ///< Column names; empty if the file has none.
  std::string header_line;                    ///< The header line as written (with its #).
  std::vector<std::vector<double>> columns;   ///< columns[c][r]: the value of row r.
  std::vector<std::vector<std::string>> raw;  ///< raw[r][c]: the cell's original text.
  std::vector<std::size_t> line_of_row;       ///< 1-based source line of each data row.

  [[nodiscard]] std::size_t rows() const { return raw.size(); }
  [[nodiscard]] std::size_t cols() const { return columns.size(); }
  /// Index of the column named `name`, or of the 0-based index written as a
  /// number; throws Error naming `source` if there is no such column.
  [[nodiscard]] std::size_t column_index(std::string_view name, const std::string& source) const;
};

/// Parses `text`; errors are one line: "<source>:<line>: <problem>".
CsvTable parse_csv(std::string_view text, const std::string& source);

/// Reads and parses a file; errors name the file.
CsvTable read_csv(const std::filesystem::path& path);

/// Splits one CSV line into trimmed cells (no quoting: sensor logs have none).
std::vector<std::string_view> split_csv_line(std::string_view line);

/// True when `cell` reads as a number, even one out of double range ("1e400"):
/// what tells a header line from a data line.
bool is_csv_number(std::string_view cell);

/// Parses one cell as a finite double; throws Error("<where>: ...") otherwise.
double parse_csv_number(std::string_view cell, const std::string& where);

}  // namespace aploop
