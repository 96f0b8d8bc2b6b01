#include "aploop/core/csv.hpp"

#include <charconv>
#include <cmath>

#include "aploop/core/error.hpp"
#include "aploop/core/file_io.hpp"
#include "aploop/core/text.hpp"

namespace aploop {

bool is_csv_number(std::string_view cell) {
  double v = 0;
  cell = trim_blanks(cell);
  if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
  const auto* end = cell.data() + cell.size();
  auto [ptr, ec] = std::from_chars(cell.data(), end, v);
  // An out-of-range number ("1e400") is still a number, not a header name:
  // parse_csv_number reports it with its line and column.
  return (ec == std::errc() || ec == std::errc::result_out_of_range) && ptr == end && !cell.empty();
}

std::vector<std::string_view> split_csv_line(std::string_view line) {
  return split_fields(line, ',');
}

double parse_csv_number(std::string_view cell, const std::string& where) {
  std::string_view s = trim_blanks(cell);
  if (s.empty()) throw Error(where + ": empty cell");
  if (s.front() == '+') s.remove_prefix(1);
  double v = 0;
  const auto* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, v);
  if (ec == std::errc::result_out_of_range)
    throw Error(where + ": number out of range '" + printable(cell) + "'");
  if (ec != std::errc() || ptr != end)
    throw Error(where + ": not a number '" + printable(cell) + "'");
  if (!std::isfinite(v))
    throw Error(where + ": value is " + printable(cell) + " (NaN/Inf not allowed)");
  return v;
}

std::size_t CsvTable::column_index(std::string_view name, const std::string& source) const {
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (header[c] == name) return c;
  }
  std::size_t index = 0;
  auto [ptr, ec] = std::from_chars(name.data(), name.data() + name.size(), index);
  if (ec == std::errc() && ptr == name.data() + name.size() && index < cols()) return index;
  throw Error(source + ": no column '" + std::string(name) + "' (the file has " +
              std::to_string(cols()) + " columns)");
}

CsvTable parse_csv(std::string_view text, const std::string& source) {
  // A byte-order mark would otherwise turn the first cell into text and the
  // first data row into a header.
  text = strip_bom(text);
  CsvTable table;
  std::size_t line_no = 0;
  std::size_t pos = 0;
  bool first = true;
  while (pos <= text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    std::string_view line = trim_blanks(text.substr(pos, nl - pos));
    pos = nl + 1;
    ++line_no;
    if (line.find('\0') != std::string_view::npos) {
      throw Error(source + ":" + std::to_string(line_no) +
                  ": binary data (NUL byte), not a CSV file");
    }
    if (line.empty()) {
      if (nl == text.size()) break;
      continue;
    }
    const std::string where = source + ":" + std::to_string(line_no);
    if (line.front() == '#') {
      if (first) {
        table.header_line = std::string(line);
        line.remove_prefix(1);
        for (auto cell : split_csv_line(line)) table.header.emplace_back(cell);
        first = false;
      }
      continue;
    }
    auto cells = split_csv_line(line);
    if (first) {
      first = false;
      bool all_numbers = true;
      for (auto cell : cells) all_numbers = all_numbers && is_csv_number(cell);
      if (!all_numbers) {
        table.header_line = std::string(line);
        for (auto cell : cells) table.header.emplace_back(cell);
        continue;
      }
    }
    const std::size_t expected = !table.header.empty() ? table.header.size()
                                 : table.rows() > 0    ? table.cols()
                                                       : cells.size();
    if (cells.size() != expected) {
      throw Error(where + ": ragged row: " + std::to_string(cells.size()) + " cells, expected " +
                  std::to_string(expected));
    }
    if (table.columns.empty()) table.columns.resize(expected);
    std::vector<std::string> raw;
    raw.reserve(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      table.columns[c].push_back(
          parse_csv_number(cells[c], where + ": column " + std::to_string(c + 1)));
      raw.emplace_back(cells[c]);
    }
    table.raw.push_back(std::move(raw));
    table.line_of_row.push_back(line_no);
    if (nl == text.size()) break;
  }
  if (table.columns.empty()) table.columns.resize(table.header.size());
  return table;
}

CsvTable read_csv(const std::filesystem::path& path) {
  return parse_csv(read_text_file(path), path.string());
}

}  // namespace aploop
