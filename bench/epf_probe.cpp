// epf_probe: a quick design-loop tool for the EPF. Runs the EPF with options
// from the command line on the 8 noisy protocol photos (bench/epf_protocol.hpp)
// and prints per-image and mean PSNR and time; --peers adds median 3x3,
// bilateral, Gaussian and NLM at the thesis's settings for comparison.
//
//   build/bench/epf_probe                       # default (improved) EPF
//   build/bench/epf_probe --mode reference --window 10 --tau 10 --peers
//   build/bench/epf_probe --no-outlier --tau-k 2.5

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "aploop/core/error.hpp"
#include "aploop/core/stopwatch.hpp"
#include "aploop/epf/image.hpp"
#include "bench_cli.hpp"
#include "epf_protocol.hpp"

namespace {

namespace ab = aploop::bench;
using ab::mean_of;

int parse_int(const std::string& text) {
  std::size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  aploop::require(used > 0 && used == text.size(),
                  [&] { return "--window: not an integer: " + text; });
  return v;
}

/// "K" or "KxL" (one size per axis).
std::vector<int> parse_window(const std::string& s) {
  std::vector<int> w;
  std::size_t start = 0;
  for (;;) {
    const std::size_t x = s.find('x', start);
    w.push_back(parse_int(s.substr(start, x - start)));
    if (x == std::string::npos) break;
    start = x + 1;
  }
  return w;
}

/// CLI11 check: a finite number (strtod would also take "nan" and "inf").
const CLI::Validator kFinite(
    [](const std::string& text) -> std::string {
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      return end != text.c_str() && *end == '\0' && std::isfinite(v)
                 ? ""
                 : "not a finite number: " + text;
    },
    "FINITE");

struct Row {
  std::string name;
  std::vector<double> psnr;  // per image
  std::vector<double> ms;    // per image
};

}  // namespace

int main(int argc, char** argv) try {
  aploop::epf::Options opt;
  bool peers = false;
  bool ablation = false;
  std::string only_image;
  CLI::App app{
      "Runs the EPF on the 8 noisy 480x320 protocol photos and prints PSNR and time per "
      "image. Unset options keep the library defaults (aploop::epf::Options).",
      "epf_probe"};
  const std::map<std::string, aploop::epf::Mode> modes = {
      {"improved", aploop::epf::Mode::kImproved},
      {"default", aploop::epf::Mode::kImproved},
      {"reference", aploop::epf::Mode::kReference}};
  app.add_option("--mode", opt.mode, "improved (= default) or reference")
      ->transform(CLI::CheckedTransformer(modes));
  app.add_option_function<std::string>(
      "--window", [&](const std::string& w) { opt.window = parse_window(w); },
      "Subwindow K or KxL");
  app.add_option("--tau", opt.tau, "Edge threshold (reference mode; default: automatic)")
      ->check(kFinite);
  app.add_flag("--no-outlier{false}", opt.outlier_stage, "Switch the outlier stage off");
  app.add_flag("--no-robust{false}", opt.robust_stats, "Plain (not robust) window statistics");
  app.add_flag("--no-soft{false}", opt.soft_edges, "Binary edge decision");
  app.add_option("--outlier-k", opt.outlier_k, "Outlier threshold in sigmas")->check(kFinite);
  app.add_option("--tau-k", opt.tau_k, "Automatic tau in sigmas")->check(kFinite);
  app.add_option("--self-weight", opt.self_weight)->check(kFinite);
  app.add_option("--outlier-floor", opt.outlier_floor)->check(kFinite);
  app.add_option("--noise-sigma", opt.noise_sigma, "Known noise sigma (default: estimated)")
      ->check(kFinite);
  app.add_option("--smooth-kernel", opt.smooth_kernel);
  app.add_option("--smooth-sigma", opt.smooth_sigma)->check(kFinite);
  const std::map<std::string, aploop::epf::ReferenceUpdate> updates = {
      {"both", aploop::epf::ReferenceUpdate::kNoiseAndNeither},
      {"noise", aploop::epf::ReferenceUpdate::kNoiseOnly}};
  app.add_option("--update", opt.update, "Reference update: both or noise")
      ->transform(CLI::CheckedTransformer(updates));
  app.add_option("--threads", opt.threads, "Threads (0: all cores)");
  app.add_option("--image", only_image, "Only the protocol photo of this name");
  app.add_flag("--peers", peers,
               "Add median 3x3, bilateral, Gaussian and NLM at the thesis's settings");
  app.add_flag("--ablation", ablation,
               "The given options, then each improved-mode part switched off in turn, as a "
               "Markdown table (mean PSNR, ms)");
  app.footer("example: epf_probe --mode reference --window 10 --tau 10 --peers");
  if (const auto code = ab::parse_command_line(app, argc, argv)) return *code;

  auto photos = aploop::bench::load_protocol_photos();
  if (!only_image.empty()) {
    std::erase_if(photos, [&](const auto& p) { return p.name != only_image; });
    aploop::require(!photos.empty(), "--image: no protocol photo named " + only_image);
  }

  const auto window = opt.resolved_window(2);
  std::string wtext;
  for (std::size_t i = 0; i < window.size(); ++i)
    wtext += (i ? "x" : "") + std::to_string(window[i]);
  char tau_buf[32];
  std::snprintf(tau_buf, sizeof tau_buf, "%g", opt.tau);
  const std::string tau_text = std::isnan(opt.tau) ? "auto" : tau_buf;
  std::snprintf(tau_buf, sizeof tau_buf, "%g", opt.outlier_k);
  const std::string outlier_k_text = std::isnan(opt.outlier_k) ? "auto" : tau_buf;
  std::printf(
      "EPF probe: mode=%s window=%s tau=%s outlier=%d(k=%s) robust=%d soft=%d tau_k=%.2f "
      "smooth=%d/%.2f self_w=%.3g floor=%.3g threads=%d\n",
      opt.mode == aploop::epf::Mode::kImproved ? "improved" : "reference", wtext.c_str(),
      tau_text.c_str(), opt.outlier_stage, outlier_k_text.c_str(), opt.robust_stats, opt.soft_edges,
      opt.tau_k, opt.smooth_kernel, opt.smooth_sigma, opt.self_weight, opt.outlier_floor,
      opt.threads);

  Row noisy{"noisy", {}, {}}, epf{"EPF", {}, {}};
  std::printf("%-10s %8s %8s %9s %9s %7s %9s\n", "image", "noisy", "EPF", "EPF ms", "tau", "edge%",
              "outliers");
  for (const auto& p : photos) {
    aploop::epf::Summary s;
    const aploop::Stopwatch watch;
    const cv::Mat out = aploop::epf::denoise_image(p.noisy, opt, &s);
    const double ms = watch.elapsed_ms();
    noisy.psnr.push_back(aploop::bench::psnr(p.original, p.noisy));
    epf.psnr.push_back(aploop::bench::psnr(p.original, out));
    epf.ms.push_back(ms);
    std::printf("%-10s %8.2f %8.2f %9.1f %9.2f %7.1f %9zu\n", p.name.c_str(), noisy.psnr.back(),
                epf.psnr.back(), ms, s.tau,
                s.windows
                    ? 100.0 * static_cast<double>(s.edge_windows) / static_cast<double>(s.windows)
                    : 0.0,
                s.outliers);
  }
  std::printf("%-10s %8.2f %8.2f %9.1f\n", "MEAN", mean_of(noisy.psnr), mean_of(epf.psnr),
              mean_of(epf.ms));

  if (ablation) {
    // Each part of the improved mode switched off in turn, from the given
    // options (normally the defaults): what each part contributes.
    struct Variant {
      std::string name;
      aploop::epf::Options options;
    };
    std::vector<Variant> variants = {{"as given", opt}};
    auto with = [&](const std::string& name, auto change) {
      aploop::epf::Options o = opt;
      change(o);
      variants.push_back({name, o});
    };
    with("no outlier stage", [](auto& o) { o.outlier_stage = false; });
    with("no robust window statistics", [](auto& o) { o.robust_stats = false; });
    with("no soft edges (binary edge decision)", [](auto& o) { o.soft_edges = false; });
    with("none of the three", [](auto& o) {
      o.outlier_stage = false;
      o.robust_stats = false;
      o.soft_edges = false;
    });
    with("reference mode, same window, tau 10", [](auto& o) {
      o.window = o.resolved_window(2);  // keep the improved window, not the reference default
      o.mode = aploop::epf::Mode::kReference;
      o.tau = 10;
    });
    std::printf("\n| variant | mean PSNR [dB] | vs as given | mean ms |\n|---|---|---|---|\n");
    double base = 0;
    for (std::size_t v = 0; v < variants.size(); ++v) {
      std::vector<double> ps, ms;
      for (const auto& p : photos) {
        const aploop::Stopwatch watch;
        const cv::Mat out = aploop::epf::denoise_image(p.noisy, variants[v].options);
        ms.push_back(watch.elapsed_ms());
        ps.push_back(aploop::bench::psnr(p.original, out));
      }
      if (v == 0) base = mean_of(ps);
      std::printf("| %s | %.2f | %+.2f | %.1f |\n", variants[v].name.c_str(), mean_of(ps),
                  mean_of(ps) - base, mean_of(ms));
    }
  }

  if (peers) {
    using aploop::bench::peer_bilateral;
    using aploop::bench::peer_gaussian;
    using aploop::bench::peer_median;
    std::vector<std::pair<std::string, std::function<cv::Mat(const cv::Mat&)>>> list = {
        {"median3", [](const cv::Mat& m) { return peer_median(m, 3); }},
        {"bilateral", [](const cv::Mat& m) { return peer_bilateral(m, 110, 5); }},
        {"gaussian", [](const cv::Mat& m) { return peer_gaussian(m, 2.0, 5); }},
    };
#if APLOOP_HAVE_OPENCV_PHOTO
    list.emplace_back("nlm",
                      [](const cv::Mat& m) { return aploop::bench::peer_nlm(m, 7, 7, 7, 21); });
#else
    std::fprintf(stderr, "epf_probe: NLM peer left out (OpenCV photo module not installed)\n");
#endif
    std::vector<Row> rows;
    for (const auto& [name, f] : list) {
      Row r{name, {}, {}};
      for (const auto& p : photos) {
        const aploop::Stopwatch watch;
        const cv::Mat out = f(p.noisy);
        r.ms.push_back(watch.elapsed_ms());
        r.psnr.push_back(aploop::bench::psnr(p.original, out));
      }
      rows.push_back(std::move(r));
    }
    std::printf(
        "\npeers at thesis settings (median 3x3; bilateral sc=110 ss=5; Gaussian 5x5 s=2; "
        "NLM h=7 hc=7 7/21), PSNR [dB]\n%-10s %8s",
        "image", "EPF");
    for (const auto& r : rows) std::printf(" %9s", r.name.c_str());
    std::printf("\n");
    for (std::size_t i = 0; i < photos.size(); ++i) {
      std::printf("%-10s %8.2f", photos[i].name.c_str(), epf.psnr[i]);
      for (const auto& r : rows) std::printf(" %9.2f", r.psnr[i]);
      std::printf("\n");
    }
    std::printf("%-10s %8.2f", "MEAN", mean_of(epf.psnr));
    double best = -1e9;
    std::string best_name;
    for (const auto& r : rows) {
      std::printf(" %9.2f", mean_of(r.psnr));
      if (mean_of(r.psnr) > best) best = mean_of(r.psnr), best_name = r.name;
    }
    std::printf("\n%-10s %8.1f", "mean ms", mean_of(epf.ms));
    for (const auto& r : rows) std::printf(" %9.1f", mean_of(r.ms));
    std::printf("\nEPF - best peer here (%s): %+.2f dB\n", best_name.c_str(),
                mean_of(epf.psnr) - best);
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "epf_probe: error: %s\n", e.what());
  return 2;
}
