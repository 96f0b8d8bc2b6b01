#pragma once
// Options validation in one dialect (design.md, "Options"), after Ceres'
// Solver::Options::IsValid: every options struct has
//   [[nodiscard]] std::string validate(std::string_view owner = "<name>") const;
// returning "" when valid, else the first problem as
//   "<owner>.<field> = <value>: must be <constraint>"
// and validating its nested options under "<owner>.<member>", so a message
// says exactly which option of which set is wrong:
//   "odometry.tracker.max_iterations = 0: must be > 0".
//
//   std::string TrackerOptions::validate(std::string_view owner) const {
//     Validator v(owner);
//     v.positive("max_iterations", max_iterations);
//     v.in_range("min_eigen", min_eigen, 0.0, 1.0);
//     return v.message();
//   }
//   ... and in the owner of a nested set: v.nested(tracker.validate(v.child("tracker")));

#include <cmath>
#include <concepts>
#include <string>
#include <string_view>

#include "aploop/core/error.hpp"

namespace aploop {

/// Formats one value for a validation message ("nan", "1e+39", "'abc'", "true").
std::string format_value(double value);
std::string format_value(long long value);
std::string format_value(unsigned long long value);
std::string format_value(bool value);
std::string format_value(std::string_view value);
inline std::string format_value(const char* value) { return format_value(std::string_view(value)); }
inline std::string format_value(const std::string& value) {
  return format_value(std::string_view(value));
}
template <std::floating_point T>
std::string format_value(T value) {
  return format_value(static_cast<double>(value));
}
template <std::integral T>
requires(!std::same_as<T, bool>) std::string format_value(T value) {
  if constexpr (std::is_signed_v<T>) {
    return format_value(static_cast<long long>(value));
  } else {
    return format_value(static_cast<unsigned long long>(value));
  }
}

/// Collects the first broken constraint of an options struct.
class Validator {
 public:
  explicit Validator(std::string_view owner) : owner_(owner) {}

  /// "<owner>.<member>": the owner name for a nested options struct.
  [[nodiscard]] std::string child(std::string_view member) const;

  /// Records "<owner>.<field> = <value>: must be <constraint>" unless `ok`.
  template <class T>
  Validator& check(bool ok, std::string_view field, const T& value, std::string_view constraint) {
    if (!ok && message_.empty()) fail(field, format_value(value), constraint);
    return *this;
  }

  /// Finite and > 0.
  template <class T>
  Validator& positive(std::string_view field, T value) {
    return check(is_finite(value) && value > T{0}, field, value, "> 0");
  }
  /// Finite and >= 0.
  template <class T>
  Validator& non_negative(std::string_view field, T value) {
    return check(is_finite(value) && value >= T{0}, field, value, ">= 0");
  }
  /// Not NaN or infinite.
  template <class T>
  Validator& finite(std::string_view field, T value) {
    return check(is_finite(value), field, value, "finite");
  }
  /// In [lo, hi] (and finite).
  template <class T, class U>
  Validator& in_range(std::string_view field, T value, U lo, U hi) {
    return check(is_finite(value) && value >= lo && value <= hi, field, value,
                 "in [" + format_value(lo) + ", " + format_value(hi) + "]");
  }
  /// >= lo (and finite).
  template <class T, class U>
  Validator& at_least(std::string_view field, T value, U lo) {
    return check(is_finite(value) && value >= lo, field, value, ">= " + format_value(lo));
  }

  /// Takes the message of a nested validate() (already prefixed with its
  /// owner, see child()) unless a problem was recorded before.
  Validator& nested(std::string message);

  /// Records a free-form problem that involves several fields:
  /// "<owner>: <text>".
  Validator& fail_if(bool broken, std::string_view text);

  [[nodiscard]] bool ok() const { return message_.empty(); }
  /// The first problem, or "" when every check passed.
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  template <class T>
  static bool is_finite(T value) {
    if constexpr (std::is_floating_point_v<T>) {
      return std::isfinite(value);
    } else {
      return true;
    }
  }
  void fail(std::string_view field, const std::string& value, std::string_view constraint);

  std::string owner_;
  std::string message_;
};

/// Throws Error(message) unless `message` is empty: for entry points that take
/// options and must refuse invalid ones (`require_valid(options.validate())`).
inline void require_valid(const std::string& message) { require(message.empty(), message); }

}  // namespace aploop
