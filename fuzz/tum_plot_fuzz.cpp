// libFuzzer target for the evaluation plots: a TUM text (any coordinates,
// far from the origin or flat) is evaluated against a shifted copy of itself
// and both plots are drawn. They must finish (the tick loop once hung on
// large offsets) and give an image, or the input is refused with
// aploop::Error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "aploop/core/error.hpp"
#include "aploop/eval/metrics.hpp"
#include "aploop/eval/report.hpp"
#include "aploop/eval/trajectory.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto gt = aploop::eval::parse_tum(text, "fuzz");
    auto est = gt;
    for (auto& pose : est.poses) pose.translation().x() += 0.01;
    aploop::eval::EvalOptions o;
    o.alignment = aploop::eval::Alignment::none;
    const auto r = aploop::eval::evaluate(gt, est, o);
    if (r.status != aploop::eval::EvalStatus::ok) return 0;
    if (aploop::eval::plot_top_view(r, 200, 200).empty()) __builtin_trap();
    if (aploop::eval::plot_error_over_distance(r, 200, 120).empty()) __builtin_trap();
  } catch (const aploop::Error&) {
  }
  return 0;
}
