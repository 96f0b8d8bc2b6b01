#include "aploop/core/text.hpp"

#include <charconv>
#include <cstdio>

namespace aploop {

std::string_view trim_blanks(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_fields(std::string_view line, char separator) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = line.find(separator, start);
    if (at == std::string_view::npos) {
      fields.push_back(trim_blanks(line.substr(start)));
      return fields;
    }
    fields.push_back(trim_blanks(line.substr(start, at - start)));
    start = at + 1;
  }
}

std::vector<std::string_view> split_tokens(std::string_view line, std::string_view extra) {
  std::vector<std::string_view> out;
  auto sep = [extra](char c) {
    return c == ' ' || c == '\t' || c == '\r' || extra.find(c) != std::string_view::npos;
  };
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && sep(line[i])) ++i;
    std::size_t j = i;
    while (j < line.size() && !sep(line[j])) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

std::string_view strip_bom(std::string_view text) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  return text;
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

std::string format_fixed(double value, int decimals) {
  char buf[64];
  const int n = std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  // Beyond 63 characters (|value| > 1e50 at few decimals) fall back to the
  // exact shortest form rather than a truncated number.
  if (n < 0 || n >= static_cast<int>(sizeof buf)) return format_number(value);
  return {buf, static_cast<std::size_t>(n)};
}

std::string join(const std::vector<std::string>& parts, std::string_view separator) {
  std::string s;
  for (const std::string& p : parts) {
    if (!s.empty()) s += separator;
    s += p;
  }
  return s;
}

std::string at_line(std::string_view source, std::size_t line) {
  return std::string(source) + ":" + std::to_string(line);
}

std::string printable(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 40)) out += (c >= 32 && c < 127) ? c : '?';
  return out;
}

}  // namespace aploop
