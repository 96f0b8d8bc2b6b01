#pragma once
// Times in fault messages, to the millisecond ("3.005", not "3.00499999999978"):
// what a reader of the log and the summary compares with the run's events.

#include <cmath>
#include <string>

#include "aploop/core/text.hpp"

namespace aploop::robot {

inline std::string fault_seconds(double s) {
  return format_number(std::round(1000.0 * s) / 1000.0);
}

}  // namespace aploop::robot
