#include "aploop/epf/options.hpp"

#include "aploop/core/validate.hpp"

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

std::string Options::validate(std::string_view owner) const {
  Validator v(owner);
  for (std::size_t d = 0; d < window.size(); ++d) {
    v.at_least("window[" + std::to_string(d) + "]", window[d], 1);
  }
  // NaN means automatic for tau, outlier_k, noise_sigma and value_range.
  v.check(std::isnan(tau) || (std::isfinite(tau) && tau >= 0), "tau", tau,
          ">= 0 and finite (or NaN = automatic)");
  v.check(smooth_kernel >= 1 && smooth_kernel % 2 == 1, "smooth_kernel", smooth_kernel,
          "odd and >= 1");
  v.non_negative("smooth_sigma", smooth_sigma);
  v.check(std::isnan(outlier_k) || (std::isfinite(outlier_k) && outlier_k > 0), "outlier_k",
          outlier_k, "> 0 and finite (or NaN = automatic)");
  v.positive("tau_k", tau_k);
  v.non_negative("self_weight", self_weight);
  v.non_negative("outlier_floor", outlier_floor);
  v.check(std::isnan(noise_sigma) || (std::isfinite(noise_sigma) && noise_sigma >= 0),
          "noise_sigma", noise_sigma, ">= 0 and finite (or NaN = estimate)");
  v.check(std::isnan(value_range) || (std::isfinite(value_range) && value_range >= 0),
          "value_range", value_range, ">= 0 and finite (or NaN = from the data)");
  v.check(threads >= 0, "threads", threads, ">= 0 (0 = all hardware threads)");
  return v.message();
}

std::string Options::validate_for(std::span<const std::size_t> shape,
                                  std::string_view owner) const {
  if (std::string problem = validate(owner); !problem.empty()) return problem;
  Validator v(owner);
  v.fail_if(shape.empty(), "the data has no axes");
  for (std::size_t d = 0; d < shape.size() && v.ok(); ++d) {
    v.fail_if(shape[d] == 0, "the data's axis " + std::to_string(d) + " is empty");
  }
  v.check(window.empty() || window.size() == 1 || window.size() == shape.size(), "window.size()",
          window.size(),
          "1 or the number of axes of the data (" + std::to_string(shape.size()) + ")");
  if (!v.ok()) return v.message();
  // A window must fit into the data (on an axis of length 1, only a window of 1).
  const auto w = resolved_window(shape.size());
  for (std::size_t d = 0; d < shape.size(); ++d) {
    v.check(
        static_cast<std::size_t>(w[d]) <= shape[d], "window[" + std::to_string(d) + "]", w[d],
        "<= the data's size on axis " + std::to_string(d) + " (" + std::to_string(shape[d]) + ")");
  }
  return v.message();
}

}  // namespace aploop::epf
