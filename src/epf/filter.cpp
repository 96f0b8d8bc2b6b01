#include "aploop/epf/filter.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "aploop/core/error.hpp"
#include "aploop/core/log.hpp"
#include "aploop/core/parallel.hpp"
#include "aploop/core/stopwatch.hpp"
#include "aploop/core/validate.hpp"
#include "grid.hpp"
#include "kernels.hpp"
#include "planar.hpp"
#include "planes.hpp"

namespace aploop::epf {
namespace {
using detail::Grid;
using detail::Plane;

constexpr std::size_t kBlock = 4096;  // samples per work item along the last axis

/// Work items: every last-axis line, cut into blocks of kBlock samples.
struct Blocks {
  const Grid& g;
  std::size_t per_line;
  [[nodiscard]] std::size_t count() const { return g.outer * per_line; }
  template <class F>
  void run(int threads, F&& fn) const {
    aploop::parallel_for(count(), threads, [&](std::size_t i) {
      const std::size_t q = i / per_line;
      const std::size_t j0 = (i % per_line) * kBlock;
      fn(q, j0, std::min(g.line, j0 + kBlock));
    });
  }
};

/// Padded planes and window statistics of the data in `source`.
struct WindowState {
  std::vector<Plane> s, m;
  Plane d;
  std::vector<const float*> s_ptr;
  std::vector<float*> m_ptr;
  detail::Planes planes{};

  WindowState(const Grid& g, const std::vector<Plane>& source, int threads)
      : d(g.plane, std::numeric_limits<float>::infinity()) {
    for (std::size_t c = 0; c < source.size(); ++c) {
      s.emplace_back(g.plane);  // written in full by fill_mirrored
      m.emplace_back(g.plane, 0.0f);
    }
    aploop::parallel_for(source.size(), threads, [&](std::size_t c) {
      g.fill_mirrored(source[c].data(), s[c].data());
      g.window_means(s[c].data(), m[c].data());
    });
    for (std::size_t c = 0; c < source.size(); ++c) {
      s_ptr.push_back(s[c].data());
      m_ptr.push_back(m[c].data());
    }
    planes = {s_ptr.data(), m_ptr.data(), d.data(), static_cast<int>(source.size())};
    Blocks{g, (g.line + kBlock - 1) / kBlock}.run(
        threads, [&](std::size_t q, std::size_t j0, std::size_t j1) {
          detail::window_stats(g, planes, q, j0, j1);
        });
  }

  [[nodiscard]] std::size_t count_edges(const Grid& g, float tau) const {
    std::size_t edges = 0;
    for (std::size_t q = 0; q < g.outer; ++q) {
      const float* row = d.data() + g.md_base(q);
      for (std::size_t j = 0; j < g.line; ++j) edges += row[j] > tau ? 1 : 0;
    }
    return edges;
  }
};

std::vector<const float*> const_ptrs(const std::vector<Plane>& planes) {
  std::vector<const float*> p;
  for (const auto& pl : planes) p.push_back(pl.data());
  return p;
}
std::vector<float*> ptrs(std::vector<Plane>& planes) {
  std::vector<float*> p;
  for (auto& pl : planes) p.push_back(pl.data());
  return p;
}

std::vector<Plane> run_reference(const std::vector<Plane>& raw,
                                 const std::vector<std::size_t>& shape, const Options& o,
                                 const std::vector<int>& window, Summary& summary) {
  const std::size_t samples = raw.empty() ? 0 : raw[0].size();
  std::vector<Plane> smoothed;
  for (const auto& plane : raw) {
    smoothed.push_back(detail::gaussian_smooth(plane, shape, o.smooth_kernel, o.smooth_sigma));
  }
  const Grid g(shape, window);
  const auto tau = static_cast<float>(std::isnan(o.tau) ? 10.0 : o.tau);
  const WindowState ws(g, smoothed, o.threads);
  std::vector<Plane> out;
  for (std::size_t c = 0; c < raw.size(); ++c) out.emplace_back(samples);
  const auto raw_ptr = const_ptrs(raw);
  const auto out_ptr = ptrs(out);
  const bool noise_only = o.update == ReferenceUpdate::kNoiseOnly;
  Blocks{g, (g.line + kBlock - 1) / kBlock}.run(
      o.threads, [&](std::size_t q, std::size_t j0, std::size_t j1) {
        detail::gather_reference(g, ws.planes, raw_ptr.data(), out_ptr.data(), tau, noise_only, q,
                                 j0, j1);
      });
  summary.tau = tau;
  summary.windows = samples;
  summary.edge_windows = ws.count_edges(g, tau);
  return out;
}

/// Outlier stage of the improved mode: a channel value is an outlier when it
/// lies further than max(outlier_k * sigma, floor) from the median of its
/// 3^dims neighbourhood (signals: 5 samples); it is replaced by that median. This is the
/// EPF's "noise" class decided with a robust centre, so impulses no longer
/// inflate the statistics of every window they fall into.
std::size_t replace_outliers(std::vector<Plane>& planes, const std::vector<std::size_t>& shape,
                             const std::vector<double>& sigma, const Options& o) {
  // Signals (one axis longer than 1) need 5 samples for a median that
  // survives two adjacent impulses; images and volumes have 9 or 27 in 3^dims.
  std::size_t long_axes = 0;
  for (auto n : shape) long_axes += n > 1 ? 1 : 0;
  std::vector<int> box(shape.size());
  for (std::size_t d = 0; d < shape.size(); ++d) {
    box[d] = static_cast<int>(std::min<std::size_t>(long_axes <= 1 ? 5 : 3, shape[d]));
    if (box[d] % 2 == 0) box[d] -= 1;
  }
  const Grid g(shape, box);
  // Images hold texture whose deviations from a 3x3 median are far larger
  // than the sensor noise; smooth signals do not (docs/epf.md, ablation).
  const double k = std::isnan(o.outlier_k) ? (long_axes <= 1 ? 4.0 : 10.0) : o.outlier_k;
  // Channels are independent: with several, each worker takes whole
  // channels (the serial parts then run in parallel too); with one, the
  // median runs block-parallel.
  const bool by_channel = planes.size() > 1;
  const int inner_threads = by_channel ? 1 : o.threads;
  std::vector<std::size_t> counts(planes.size(), 0);
  aploop::parallel_for(planes.size(), by_channel ? o.threads : 1, [&](std::size_t c) {
    std::size_t& replaced = counts[c];
    Plane padded(g.plane);
    Plane median(planes[c].size());
    auto& plane = planes[c];
    g.fill_mirrored(plane.data(), padded.data());
    Blocks{g, (g.line + kBlock - 1) / kBlock}.run(
        inner_threads, [&](std::size_t q, std::size_t j0, std::size_t j1) {
          detail::box_median(g, padded.data(), median.data(), q, j0, j1);
        });
    // Without a known sigma, take it from the same medians: for Gaussian
    // noise, median|x - box median| = c(n) * sigma, c from a 2e6-sample
    // simulation (n = 3, 5, 9, 27). Each impulse disturbs one residual only,
    // unlike a Laplacian whose support spreads it over 3^dims.
    double channel_sigma = sigma.empty() ? 0.0 : sigma[c];
    if (sigma.empty()) {
      const std::size_t n = g.window_size;
      const double c_n = n == 3    ? 0.31396
                         : n == 5  ? 0.48978
                         : n == 9  ? 0.58260
                         : n == 27 ? 0.64660
                                   : 0.0;
      if (c_n > 0) {
        // 2^14 residuals on a fixed stride suffice (standard error ~1 %).
        const std::size_t step = std::max<std::size_t>(1, plane.size() >> 14);
        std::vector<float> dev;
        dev.reserve(plane.size() / step + 1);
        for (std::size_t i = 0; i < plane.size(); i += step)
          dev.push_back(std::abs(plane[i] - median[i]));
        auto mid = dev.begin() + static_cast<std::ptrdiff_t>(dev.size() / 2);
        std::nth_element(dev.begin(), mid, dev.end());
        channel_sigma = static_cast<double>(*mid) / c_n;
      }
    }
    float lo = 0;
    float hi = 0;
    detail::min_max(plane.data(), plane.size(), &lo, &hi);
    const double range = std::isnan(o.value_range) ? hi - lo : o.value_range;
    const auto threshold = static_cast<float>(std::max(k * channel_sigma, o.outlier_floor * range));
    // Pass 1: candidates against the plain box median.
    Plane flags(plane.size(), 0.0f);
    std::vector<std::size_t> candidates;
    for (std::size_t i = 0; i < plane.size(); ++i) {
      if (std::abs(plane[i] - median[i]) > threshold) {
        flags[i] = 1.0f;
        candidates.push_back(i);
      }
    }
    // Pass 2: a candidate's median is taken again over its neighbours that
    // are not candidates themselves. Two impulses next to an edge can drag
    // the plain median across it and flag a clean sample; this pass clears
    // such false alarms and gives real impulses a replacement value that
    // other impulses did not bias.
    Plane padded_flags(g.plane);
    g.fill_mirrored(flags.data(), padded_flags.data());
    std::vector<float> values;
    for (std::size_t i : candidates) {
      const std::size_t q = i / g.line;
      const std::size_t centre = g.s_base(q) + i % g.line;
      values.clear();
      for (const std::ptrdiff_t off : g.offset) {
        const auto at = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(centre) + off);
        if (padded_flags[at] == 0.0f) values.push_back(padded[at]);
      }
      float replacement = median[i];
      float farthest = std::abs(plane[i] - replacement);
      if (!values.empty()) {
        // With an even count the median is any value between the two middle
        // ones: the sample is an outlier only if it is far from both (an
        // impulse beside an edge must not move the edge). It takes their
        // mean where they agree (smooth data: exact on a ramp), else the
        // nearer one (they straddle an edge).
        std::sort(values.begin(), values.end());
        const float low = values[(values.size() - 1) / 2];
        const float high = values[values.size() / 2];
        const float dl = std::abs(plane[i] - low);
        const float dh = std::abs(plane[i] - high);
        replacement = high - low <= threshold ? 0.5f * (low + high) : (dl <= dh ? low : high);
        farthest = std::min(dl, dh);
      }
      if (farthest > threshold) {
        plane[i] = replacement;
        ++replaced;
      }
    }
  });
  std::size_t replaced = 0;
  for (auto n : counts) replaced += n;
  return replaced;
}

std::vector<double> channel_sigmas(const std::vector<Plane>& planes,
                                   const std::vector<std::size_t>& shape, int threads = 1) {
  std::vector<double> s(planes.size());
  aploop::parallel_for(planes.size(), threads,
                       [&](std::size_t c) { s[c] = detail::plane_noise_sigma(planes[c], shape); });
  return s;
}

double mean_of(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return v.empty() ? 0 : sum / static_cast<double>(v.size());
}

std::vector<Plane> run_improved(std::vector<Plane> planes, const std::vector<std::size_t>& shape,
                                const Options& o, const std::vector<int>& window,
                                Summary& summary) {
  const std::size_t samples = planes.empty() ? 0 : planes[0].size();
  // Ablation only (robust_stats = false): window statistics from the raw data.
  std::vector<Plane> raw;
  if (!o.robust_stats) raw = planes;
  const bool known_sigma = !std::isnan(o.noise_sigma);
  if (o.outlier_stage) {
    const auto sigma = known_sigma ? std::vector<double>(planes.size(), o.noise_sigma)
                                   : std::vector<double>{};  // empty: estimate from the medians
    summary.outliers = replace_outliers(planes, shape, sigma, o);
  }
  // Re-estimated on the cleaned data: the remaining noise is what tau must
  // separate from structure.
  summary.noise_sigma =
      known_sigma ? o.noise_sigma : mean_of(channel_sigmas(planes, shape, o.threads));
  const double tau = std::isnan(o.tau) ? o.tau_k * summary.noise_sigma : o.tau;
  summary.tau = tau;
  summary.windows = samples;
  if (tau <= 0) {  // nothing is noise at tau 0: the cleaned data are the result
    summary.edge_windows = samples;
    return planes;
  }
  const Grid g(shape, window);
  const WindowState ws(g, o.robust_stats ? planes : raw, o.threads);
  std::vector<Plane> out;
  for (std::size_t c = 0; c < planes.size(); ++c) out.emplace_back(samples);
  const auto self_ptr = const_ptrs(planes);
  const auto out_ptr = ptrs(out);
  const auto ftau = static_cast<float>(tau);
  const auto self_weight = static_cast<float>(o.self_weight * tau * tau);
  Blocks{g, (g.line + kBlock - 1) / kBlock}.run(
      o.threads, [&](std::size_t q, std::size_t j0, std::size_t j1) {
        detail::gather_improved(g, ws.planes, self_ptr.data(), out_ptr.data(), ftau, o.soft_edges,
                                self_weight, q, j0, j1);
      });
  summary.edge_windows = ws.count_edges(g, ftau);
  return out;
}

}  // namespace

std::string Summary::brief() const {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "tau %.3g, noise sigma %.3g, edge windows %zu/%zu, outliers %zu, %.2f ms", tau,
                noise_sigma, edge_windows, windows, outliers, milliseconds);
  return buf;
}

namespace detail {

std::vector<Plane> filter_planes(std::vector<Plane> planes, const std::vector<std::size_t>& shape,
                                 const Options& options, Summary* summary) {
  const Stopwatch stopwatch;
  if (planes.empty() || planes.size() > static_cast<std::size_t>(kMaxChannels)) {
    throw Error("data: " + std::to_string(planes.size()) + " channels (1.." +
                std::to_string(kMaxChannels) + " supported)");
  }
  require_valid(options.validate_for(shape));
  Summary local;
  const auto window = options.resolved_window(shape.size());
  auto out = options.mode == Mode::kReference
                 ? run_reference(planes, shape, options, window, local)
                 : run_improved(std::move(planes), shape, options, window, local);
  local.milliseconds = stopwatch.elapsed_ms();
  // For --verbose: which instruction set ran and what the filter decided.
  APLOOP_LOG(debug, [&] {
    std::string w;
    for (const int k : window) w += (w.empty() ? "" : "x") + std::to_string(k);
    return std::string("epf: ") + (options.mode == Mode::kReference ? "reference" : "improved") +
           " mode on Highway " + target_name(dispatched_target()) + ", window " + w + ", " +
           local.brief();
  }());
  if (summary) *summary = local;
  return out;
}

}  // namespace detail

Array filter(const Array& in, const Options& options, Summary* summary) {
  if (in.channels < 1 || in.channels > detail::kMaxChannels) {
    throw Error("data: " + std::to_string(in.channels) + " channels (1.." +
                std::to_string(detail::kMaxChannels) + " supported)");
  }
  if (in.data.size() != in.samples() * static_cast<std::size_t>(in.channels)) {
    throw Error("data: " + std::to_string(in.data.size()) + " values do not fit " + in.describe());
  }
  require_valid(options.validate_for(in.shape));
  detail::require_finite(in);
  return detail::merge_channels(
      detail::filter_planes(detail::split_channels(in), in.shape, options, summary), in.shape);
}

double estimate_noise_sigma(const Array& in) {
  detail::require_finite(in);
  // Impulses next to each other contaminate up to 3^dims residuals each and
  // bias the median upward; remove them first, as the improved mode does.
  auto planes = detail::split_channels(in);
  replace_outliers(planes, in.shape, {}, Options{});
  return mean_of(channel_sigmas(planes, in.shape));
}

}  // namespace aploop::epf
