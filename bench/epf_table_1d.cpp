// epf_table_1d: the thesis's 1-D denoising table regenerated: 3 signals x 3
// noises x 1000 trials of 1000 samples, fixed seeds, the thesis's baselines
// (Gaussian kernel 7 sigma 3, bilateral sigma_c 30 sigma_s 30, median 9) and
// EPF (reference N = 11 tau = 30, and the default improved mode), with the
// thesis's numbers beside ours and the best filter marked per setting.
//
// Amplitudes (the thesis gives none; bench/epf_protocol.cpp signal_spec()):
// the peak is set by the thesis's "none / Gauss" PSNR (peak = 10 *
// 10^(PSNR/20): line 130, sawtooth 120, sinusoid 100), impulses are the
// signal's own min and max, the range makes the "none / s&p" RMSE match.
//
//   build/bench/epf_table_1d [--trials N] [--img-dir docs/img] [--no-images]

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/core/error.hpp"
#include "aploop/core/progress.hpp"
#include "aploop/epf/signal.hpp"
#include "bench_cli.hpp"
#include "epf_protocol.hpp"

namespace {

namespace ab = aploop::bench;
using ab::Noise1d;
using ab::Signal1d;
using Signal = std::vector<double>;

struct Cell {
  double rmse, psnr;
};
// ../shared/spec/results.md, EPF 1-D table: [signal][filter][noise], filters
// none, EPF, bilateral, Gaussian, median; noises Gauss, s&p, both.
constexpr Cell kThesis[3][5][3] = {
    {{{10.0, 22.3}, {15.2, 16.4}, {18.1, 17.2}},
     {{2.6, 32.3}, {3.9, 28.5}, {5.1, 26.7}},
     {{6.9, 25.3}, {15.2, 16.4}, {16.5, 17.7}},
     {{6.0, 25.3}, {7.8, 22.2}, {8.7, 22.1}},
     {{5.1, 26.8}, {4.1, 27.9}, {6.0, 25.4}}},
    {{{10.0, 21.6}, {14.1, 17.1}, {17.1, 17.0}},
     {{3.7, 29.3}, {4.6, 26.5}, {6.6, 24.5}},
     {{7.0, 24.4}, {14.0, 17.1}, {15.5, 17.5}},
     {{7.6, 22.6}, {8.8, 20.9}, {9.6, 20.6}},
     {{5.7, 25.2}, {5.8, 24.9}, {7.4, 23.1}}},
    {{{10.0, 20.1}, {12.9, 17.8}, {16.1, 16.0}},
     {{2.7, 29.5}, {2.6, 29.8}, {4.4, 25.6}},
     {{6.7, 23.0}, {12.8, 17.9}, {14.4, 16.9}},
     {{3.9, 26.7}, {5.0, 24.2}, {6.3, 22.6}},
     {{4.1, 26.1}, {0.6, 46.1}, {4.5, 25.6}}},
};

constexpr Signal1d kSignals[3] = {Signal1d::kAlternating, Signal1d::kSawtooth, Signal1d::kSinusoid};
constexpr Noise1d kNoises[3] = {Noise1d::kGauss, Noise1d::kSaltPepper, Noise1d::kBoth};

struct Method {
  std::string name;
  int thesis_row;  // index into kThesis[s][.], -1 = none
  std::function<Signal(const Signal&)> run;
};

Signal run_epf(const Signal& x, const aploop::epf::Options& opt) {
  return aploop::epf::denoise_signal({x}, opt).front();
}

std::uint32_t trial_seed(int s, int n, int trial) {
  // One seed per (signal, noise, trial): any cell can be rerun on its own.
  return 1'000'000u + 100'000u * static_cast<std::uint32_t>(3 * s + n) +
         static_cast<std::uint32_t>(trial);
}

// Draws the signals of one panel into `img` (y axis from lo to hi).
void plot_panel(cv::Mat& img, const std::vector<std::pair<const Signal*, cv::Scalar>>& curves,
                const Signal& noisy, double lo, double hi, const std::string& title) {
  const int w = img.cols, h = img.rows, top = 24, bottom = 8;
  auto y_of = [&](double v) {
    return static_cast<int>(std::lround(top + (hi - v) / (hi - lo) * (h - top - bottom)));
  };
  auto x_of = [&](std::size_t i, std::size_t n) {
    return static_cast<int>(std::lround(static_cast<double>(i) * (w - 1) / (n - 1)));
  };
  img.setTo(cv::Scalar(255, 255, 255));
  // The first `shown` samples only: 2 px per sample keeps single impulses visible.
  const std::size_t shown = std::min<std::size_t>(noisy.size(), 500);
  for (std::size_t i = 0; i < shown; ++i) {
    cv::circle(img, {x_of(i, shown), y_of(noisy[i])}, 2, cv::Scalar(200, 200, 200), cv::FILLED,
               cv::LINE_AA);
  }
  int thickness = 3;  // the clean signal (first) thick, underneath the filtered ones
  for (const auto& [sig, colour] : curves) {
    for (std::size_t i = 1; i < shown; ++i) {
      cv::line(img, {x_of(i - 1, shown), y_of((*sig)[i - 1])}, {x_of(i, shown), y_of((*sig)[i])},
               colour, thickness, cv::LINE_AA);
    }
    thickness = 1;
  }
  cv::putText(img, title, {6, 17}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
}

}  // namespace

int main(int argc, char** argv) try {
  int trials = 1000;
  std::string img_dir = "docs/img";
  bool images = true;
  CLI::App app{
      "The thesis's 1-D denoising table (three signals, three noise types) for the EPF and "
      "its 1-D peers, Markdown on stdout, figures to <img-dir>.",
      "epf_table_1d"};
  app.add_option("--trials", trials, "Noise draws per cell (fixed seeds)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--img-dir", img_dir, "Folder of the figures")->capture_default_str();
  app.add_flag("--no-images{false}", images, "Write no figure");
  app.footer("example: epf_table_1d --trials 1000 > out/bench/epf_table_1d.md");
  if (const auto code = ab::parse_command_line(app, argc, argv)) return *code;

  aploop::epf::Options reference;
  reference.mode = aploop::epf::Mode::kReference;
  reference.window = {11};
  reference.tau = 30;
  reference.threads = 1;          // 1000-sample signals: threads would only add overhead
  aploop::epf::Options improved;  // defaults, nothing tuned
  improved.threads = 1;

  const std::vector<Method> methods = {
      {"none", 0, [](const Signal& x) { return x; }},
      {"reference EPF N=11 tau=30", 1, [&](const Signal& x) { return run_epf(x, reference); }},
      {"default EPF", 1, [&](const Signal& x) { return run_epf(x, improved); }},
      {"bilateral sc=30 ss=30", 2,
       [](const Signal& x) { return ab::peer_bilateral_1d(x, 30, 30); }},
      {"Gaussian k=7 s=3", 3, [](const Signal& x) { return ab::peer_gaussian_1d(x, 7, 3); }},
      {"median 9", 4, [](const Signal& x) { return ab::peer_median_1d(x, 9); }},
  };
  const std::size_t m_count = methods.size();

  // results[s][n][m] = mean over trials.
  std::vector<std::vector<std::vector<Cell>>> results(
      3, std::vector<std::vector<Cell>>(3, std::vector<Cell>(m_count, Cell{0, 0})));
  aploop::Progress progress("epf_table_1d", 9 * static_cast<std::size_t>(trials));
  for (int s = 0; s < 3; ++s) {
    const Signal clean = ab::make_signal(kSignals[s]);
    for (int n = 0; n < 3; ++n) {
      std::vector<double> sum_rmse(m_count, 0);
      for (int t = 0; t < trials; ++t) {
        std::mt19937 rng(trial_seed(s, n, t));
        const Signal noisy = ab::add_noise_1d(clean, kSignals[s], kNoises[n], rng);
        for (std::size_t m = 0; m < m_count; ++m) {
          const Signal out = methods[m].run(noisy);
          sum_rmse[m] += ab::rmse(clean, out);
        }
        progress.advance();
      }
      // PSNR from the mean RMSE, not the mean of per-trial PSNRs: a median
      // restores some s&p trials of the alternating line exactly (RMSE 0,
      // PSNR +inf), which would make the mean infinite.
      const double peak = *std::max_element(clean.begin(), clean.end());
      for (std::size_t m = 0; m < m_count; ++m) {
        const double e = sum_rmse[m] / trials;
        results[s][n][m] = {
            e, e > 0 ? 20.0 * std::log10(peak / e) : std::numeric_limits<double>::infinity()};
      }
    }
  }
  progress.finish();

  std::printf("## 1-D denoising: 3 signals x 3 noises x %d trials of 1000 samples\n\n", trials);
  std::printf(
      "Noise: Gaussian sigma 10 on every sample; s&p: exactly 5 %% of the samples (50, "
      "distinct, random) set to the signal's min or max; both: Gaussian, then s&p. "
      "Borders mirrored (reflect-101). RMSE = mean of the per-trial RMSEs; PSNR = "
      "20 log10(max(clean) / mean RMSE) (a per-trial PSNR is +inf when a median restores a "
      "trial exactly). Bilateral window: OpenCV's rule, radius round(1.5 ss) = 45 samples."
      "\n\nAmplitudes (chosen so the 'none' rows match the "
      "thesis; see below):\n\n");
  for (int s = 0; s < 3; ++s) {
    const auto& sp = ab::signal_spec(kSignals[s]);
    std::printf("- %s: from %g to %g, impulses %g / %g\n", sp.name, sp.low, sp.high, sp.impulse_low,
                sp.impulse_high);
  }
  std::printf(
      "\nCells: ours RMSE / PSNR (thesis RMSE / PSNR); **bold** = best of our filters "
      "in that setting by PSNR (ties within 0.05 dB all bold).\n\n");
  std::printf("| signal | filter | Gauss | s&p | both |\n|---|---|---|---|---|\n");
  int default_best_count = 0;
  std::vector<std::string> margins;
  for (int s = 0; s < 3; ++s) {
    std::array<double, 3> best{};
    for (int n = 0; n < 3; ++n) {
      best[n] = -std::numeric_limits<double>::infinity();
      for (std::size_t m = 1; m < m_count; ++m) best[n] = std::max(best[n], results[s][n][m].psnr);
    }
    for (std::size_t m = 0; m < m_count; ++m) {
      std::printf("| %s | %s |", m == 0 ? ab::signal_spec(kSignals[s]).name : "",
                  methods[m].name.c_str());
      for (int n = 0; n < 3; ++n) {
        const Cell& c = results[s][n][m];
        const bool is_best = m > 0 && c.psnr >= best[n] - 0.05;
        const Cell& t = kThesis[s][methods[m].thesis_row][n];
        std::printf(" %s%.1f / %.1f%s (%.1f / %.1f) |", is_best ? "**" : "", c.rmse, c.psnr,
                    is_best ? "**" : "", t.rmse, t.psnr);
      }
      std::printf("\n");
    }
    for (int n = 0; n < 3; ++n) {
      // Margin of the default EPF over the best *other* filter of the setting.
      double other = -std::numeric_limits<double>::infinity();
      std::string other_name;
      for (std::size_t m = 1; m < m_count; ++m) {
        if (m == 2) continue;
        if (results[s][n][m].psnr > other)
          other = results[s][n][m].psnr, other_name = methods[m].name;
      }
      const double d = results[s][n][2].psnr - other;
      if (d >= -0.05) ++default_best_count;
      char b[200];
      std::snprintf(b, sizeof b,
                    "%s / %s: default EPF %.2f dB, best other %s %.2f dB, margin %+.2f dB",
                    ab::signal_spec(kSignals[s]).name, ab::noise_name(kNoises[n]),
                    results[s][n][2].psnr, other_name.c_str(), other, d);
      margins.emplace_back(b);
    }
  }
  std::printf(
      "\nThe thesis's EPF row is printed beside both EPF rows.\n\n### Default EPF against "
      "the best other filter per setting\n\n");
  for (const auto& m : margins) std::printf("- %s\n", m.c_str());
  std::printf("\nDefault EPF best or tied-best (within 0.05 dB) in %d of 9 settings.\n",
              default_best_count);

  if (images) {
    // One trial per signal with both noises: what the numbers look like.
    const int panel_h = 260, width = 1000;
    std::vector<cv::Mat> panels;
    for (int s = 0; s < 3; ++s) {
      const Signal clean = ab::make_signal(kSignals[s]);
      std::mt19937 rng(trial_seed(s, 2, 0));
      const Signal noisy = ab::add_noise_1d(clean, kSignals[s], Noise1d::kBoth, rng);
      const Signal epf = run_epf(noisy, improved);
      const Signal med = ab::peer_median_1d(noisy, 9);
      const auto& sp = ab::signal_spec(kSignals[s]);
      cv::Mat panel(panel_h, width, CV_8UC3);
      char title[200];
      std::snprintf(title, sizeof title,
                    "%s, Gauss+s&p (trial 0, samples 0-499): noisy %.1f dB, default EPF %.1f dB, "
                    "median 9 %.1f dB",
                    sp.name, ab::psnr(clean, noisy), ab::psnr(clean, epf), ab::psnr(clean, med));
      plot_panel(panel,
                 {{&clean, cv::Scalar(120, 120, 120)},
                  {&med, cv::Scalar(40, 160, 40)},
                  {&epf, cv::Scalar(0, 0, 220)}},
                 noisy, sp.low - 45, sp.high + 45, title);
      panels.push_back(panel);
    }
    cv::Mat legend(26, width, CV_8UC3, cv::Scalar(255, 255, 255));
    const std::pair<const char*, cv::Scalar> items[] = {{"clean", cv::Scalar(120, 120, 120)},
                                                        {"noisy (dots)", cv::Scalar(200, 200, 200)},
                                                        {"default EPF", cv::Scalar(0, 0, 220)},
                                                        {"median 9", cv::Scalar(40, 160, 40)}};
    int x = 10;
    for (const auto& [label, colour] : items) {
      cv::line(legend, {x, 13}, {x + 30, 13}, colour, 2, cv::LINE_AA);
      cv::putText(legend, label, {x + 36, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0),
                  1, cv::LINE_AA);
      x += 200;
    }
    panels.push_back(legend);
    cv::Mat figure;
    cv::vconcat(panels, figure);
    const auto path = std::filesystem::path(img_dir) / "epf_1d_plot.png";
    ab::write_png(path, figure);
    std::printf("\n1-D plot: `%s`\n", path.c_str());
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "epf_table_1d: error: %s\n", e.what());
  return 2;
}
