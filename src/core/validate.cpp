#include "aploop/core/validate.hpp"

#include "aploop/core/csv.hpp"

namespace aploop {

std::string format_value(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return format_number(value);
}
std::string format_value(long long value) { return std::to_string(value); }
std::string format_value(unsigned long long value) { return std::to_string(value); }
std::string format_value(bool value) { return value ? "true" : "false"; }
std::string format_value(std::string_view value) {
  std::string quoted = "'";
  quoted.append(value);
  quoted += "'";
  return quoted;
}

std::string Validator::child(std::string_view member) const {
  std::string name = owner_;
  if (!name.empty()) name += ".";
  name.append(member);
  return name;
}

void Validator::fail(std::string_view field, const std::string& value,
                     std::string_view constraint) {
  message_ = child(field) + " = " + value + ": must be ";
  message_.append(constraint);
}

Validator& Validator::nested(std::string message) {
  if (message_.empty()) message_ = std::move(message);
  return *this;
}

Validator& Validator::fail_if(bool broken, std::string_view text) {
  if (broken && message_.empty()) {
    message_ = owner_.empty() ? std::string() : owner_ + ": ";
    message_.append(text);
  }
  return *this;
}

}  // namespace aploop
