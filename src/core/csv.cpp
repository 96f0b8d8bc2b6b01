#include "aploop/core/csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "aploop/core/error.hpp"

namespace aploop {
namespace {

bool is_number(std::string_view cell) {
  double v = 0;
  cell = trim_blanks(cell);
  if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
  const auto* end = cell.data() + cell.size();
  auto [ptr, ec] = std::from_chars(cell.data(), end, v);
  return ec == std::errc() && ptr == end && !cell.empty();
}

std::string printable(std::string_view cell) {
  std::string out;
  for (char c : cell.substr(0, 40)) out += (c >= 32 && c < 127) ? c : '?';
  return out;
}

}  // namespace

std::string_view trim_blanks(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_csv_line(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      cells.push_back(trim_blanks(line.substr(start)));
      break;
    }
    cells.push_back(trim_blanks(line.substr(start, comma - start)));
    start = comma + 1;
  }
  return cells;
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

std::string format_number(double value) {
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
  return {buf, ptr};
}

std::string format_number(float value) {
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
  return {buf, ptr};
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
      for (auto cell : cells) all_numbers = all_numbers && is_number(cell);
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
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error(path.string() + ": read error");
  return parse_csv(ss.str(), path.string());
}

}  // namespace aploop
