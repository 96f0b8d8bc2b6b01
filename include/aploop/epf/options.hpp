#pragma once
// Options of the Edge-Preserving Filter (EPF). Two modes:
//  - kReference: the thesis's EPF exactly as ../shared/spec/epf.md defines it
//    (sliding windows, mirrored borders, Gaussian pre-smoothing, distance
//    matrix, delta_m, threshold tau, weights (tau - delta)^2, window-border
//    rule, Omega initialised with 1).
//  - kImproved (the default): the same window/edge/noise/neither idea with
//    robust statistics and a separate outlier stage; see docs/epf.md.

#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace aploop::epf {

enum class Mode {
  kImproved,   ///< Default: robust EPF (outlier stage + robust windows + automatic tau).
  kReference,  ///< The thesis's algorithm, for reproduction.
};

/// The open reading of the thesis's accumulation step (epf.md, step 5): which
/// non-edge samples are pulled toward their window mean.
enum class ReferenceUpdate {
  kNoiseAndNeither,  ///< Both classes (what the author's OpenCV contrib code does). Default.
  kNoiseOnly,        ///< Only samples with delta_rs > tau.
};

struct Options {
  Mode mode = Mode::kImproved;

  /// Window size per axis in samples, outermost axis first (for an image:
  /// {rows, cols}). One value applies to every axis. Empty: the mode's
  /// default (see default_window()).
  std::vector<int> window;

  /// Threshold tau in sample units (Euclidean distance over channels).
  /// NaN = automatic: the improved mode derives it from the estimated noise
  /// level; the reference mode uses the thesis's 10.
  double tau = std::numeric_limits<double>::quiet_NaN();

  /// Gaussian pre-smoothing of the reference mode (step 2): odd kernel size
  /// in samples and sigma. The thesis's defaults (5, 0.3) are almost identity.
  int smooth_kernel = 5;
  double smooth_sigma = 0.3;

  /// Reference mode: which classes are updated (the thesis leaves it open).
  ReferenceUpdate update = ReferenceUpdate::kNoiseAndNeither;

  // --- improved mode (ablation switches; defaults are the documented design) ---
  /// Stage 1: detect impulses per channel against the robust window median
  /// and replace them before smoothing.
  bool outlier_stage = true;
  /// Outlier threshold in units of the estimated noise sigma. NaN =
  /// automatic: 4 for signals (one axis longer than 1), 10 for images and
  /// volumes, whose texture deviates from a 3x3 median far more than noise.
  double outlier_k = std::numeric_limits<double>::quiet_NaN();
  /// Automatic tau = tau_k * sigma_noise (sigma per channel).
  double tau_k = 4.5;
  /// Window means and distances are taken over the cleaned data (impulses
  /// replaced); false takes them over the raw data (for the ablation).
  bool robust_stats = true;
  /// Soft weights instead of the binary edge decision per window.
  bool soft_edges = true;
  /// Weight of a sample's own (cleaned) value, in units of tau^2; the windows
  /// containing it add up to about N * tau^2 / 4 in flat regions.
  double self_weight = 0.05;
  /// Known noise sigma of the data (per channel, sample units); NaN = estimate
  /// it from the data. Used for the outlier threshold and the automatic tau.
  double noise_sigma = std::numeric_limits<double>::quiet_NaN();
  /// Value range used by outlier_floor; NaN = max - min of each channel.
  double value_range = std::numeric_limits<double>::quiet_NaN();
  /// Outlier threshold floor as a fraction of the channel's value range, so
  /// noise-free data with impulses (estimated sigma 0) still keeps its detail.
  double outlier_floor = 0.02;

  /// Worker threads; 0 = all hardware threads. Results never depend on it.
  int threads = 0;

  /// "" if the options are valid, else the first problem as
  /// "<owner>.<field> = <value>: must be <constraint>" (core/validate.hpp).
  [[nodiscard]] std::string validate(std::string_view owner = "epf") const;
  /// validate(), then the checks against data of `shape` (the window must
  /// have one size or one per axis, and fit into the data).
  [[nodiscard]] std::string validate_for(std::span<const std::size_t> shape,
                                         std::string_view owner = "epf") const;

  /// The window actually used for data of `dims` axes (expands one value to
  /// all axes; fills the mode's default when empty).
  [[nodiscard]] std::vector<int> resolved_window(std::size_t dims) const;
};

/// The mode's default window: reference 10 per axis for images/volumes and 11
/// for 1-D (the thesis's settings); improved: see docs/epf.md.
std::vector<int> default_window(Mode mode, std::size_t dims);

}  // namespace aploop::epf
