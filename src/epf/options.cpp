#include "aploop/epf/options.hpp"

namespace aploop::epf {

std::vector<int> default_window(Mode mode, std::size_t dims) {
  if (mode == Mode::kReference) {
    // The thesis: 10x10 for images (at least; image size / 150), N = 11 for 1-D.
    return std::vector<int>(dims, dims == 1 ? 11 : 10);
  }
  // Improved mode: windows just large enough for stable statistics; the edge
  // decision then fails on fewer windows near structure (docs/epf.md).
  return std::vector<int>(dims, dims == 1 ? 11 : 3);
}

std::vector<int> Options::resolved_window(std::size_t dims) const {
  if (window.empty()) return default_window(mode, dims);
  if (window.size() == 1) return std::vector<int>(dims, window[0]);
  return window;
}

std::string Options::validate(std::span<const std::size_t> shape) const {
  if (shape.empty()) return "data: no axes";
  for (std::size_t d = 0; d < shape.size(); ++d) {
    if (shape[d] == 0) return "data: axis " + std::to_string(d) + " is empty";
  }
  if (!window.empty() && window.size() != 1 && window.size() != shape.size()) {
    return "window: " + std::to_string(window.size()) + " sizes given for data with " +
           std::to_string(shape.size()) + " axes";
  }
  const auto w = resolved_window(shape.size());
  for (std::size_t d = 0; d < shape.size(); ++d) {
    if (w[d] < 1)
      return "window: size " + std::to_string(w[d]) + " < 1 on axis " + std::to_string(d);
    // A window is allowed to span a whole axis of length 1 (a 1-row image)
    // only if it is 1 there; otherwise it must fit into the data.
    if (static_cast<std::size_t>(w[d]) > shape[d]) {
      return "window: size " + std::to_string(w[d]) + " larger than the data (" +
             std::to_string(shape[d]) + ") on axis " + std::to_string(d);
    }
  }
  if (std::isinf(tau) || (!std::isnan(tau) && tau < 0)) {
    return "tau: must be >= 0 and finite (or automatic), got " + std::to_string(tau);
  }
  if (smooth_kernel < 1 || smooth_kernel % 2 == 0) {
    return "smooth_kernel: must be odd and >= 1, got " + std::to_string(smooth_kernel);
  }
  if (!(smooth_sigma >= 0) || std::isinf(smooth_sigma))
    return "smooth_sigma: must be >= 0 and finite";
  if (!std::isnan(outlier_k) && (!(outlier_k > 0) || std::isinf(outlier_k))) {
    return "outlier_k: must be > 0 and finite (or NaN = automatic)";
  }
  if (!(tau_k > 0) || std::isinf(tau_k)) return "tau_k: must be > 0 and finite";
  if (!(self_weight >= 0) || std::isinf(self_weight)) return "self_weight: must be >= 0 and finite";
  if (!(outlier_floor >= 0) || std::isinf(outlier_floor))
    return "outlier_floor: must be >= 0 and finite";
  if (std::isinf(noise_sigma) || noise_sigma < 0)
    return "noise_sigma: must be >= 0 and finite (or NaN = estimate)";
  if (std::isinf(value_range) || value_range < 0)
    return "value_range: must be >= 0 and finite (or NaN = from the data)";
  if (threads < 0) return "threads: must be >= 0 (0 = all hardware threads)";
  return {};
}

}  // namespace aploop::epf
