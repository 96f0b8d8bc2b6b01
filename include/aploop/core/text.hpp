#pragma once
// Text helpers shared by every line-based reader (CSV, TUM, PLY headers,
// OCamCalib, SEM rows): one trim, one tokeniser, one number formatter.

#include <string>
#include <string_view>
#include <vector>

namespace aploop {

/// `s` without leading blanks/tabs and trailing blanks/tabs/CR.
std::string_view trim_blanks(std::string_view s);

/// Splits at every `separator`, keeping empty fields and trimming each one
/// (CSV cells: "a, ,b" -> {"a", "", "b"}).
std::vector<std::string_view> split_fields(std::string_view line, char separator);

/// Splits at runs of blanks, tabs and CR, plus any character of `extra`
/// (e.g. "," for TUM files written with commas); empty tokens are dropped.
std::vector<std::string_view> split_tokens(std::string_view line, std::string_view extra = {});

/// "source:line", how every reader's message names where the input broke.
std::string at_line(std::string_view source, std::size_t line);

/// Strips a UTF-8 byte-order mark from the start of a text (editors on
/// Windows write one; it must not become part of the first cell).
std::string_view strip_bom(std::string_view text);

/// Shortest text that reads back as the same double ("%.17g" is too noisy).
std::string format_number(double value);
/// Shortest text that reads back as the same float (for float results).
std::string format_number(float value);

/// `value` with exactly `decimals` digits after the point ("%.*f"), for
/// tables and reports where columns must line up.
std::string format_fixed(double value, int decimals);

/// The parts separated by `separator` ("a, b, c"), e.g. the known names in a
/// message or a --help footer.
std::string join(const std::vector<std::string>& parts, std::string_view separator = ", ");

/// Up to 40 characters of `s`, non-printable ones as '?': for quoting
/// untrusted text in a one-line error message.
std::string printable(std::string_view s);

}  // namespace aploop
