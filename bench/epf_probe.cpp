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
#include <cstdlib>
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/core/error.hpp"
#include "aploop/epf/image.hpp"
#include "epf_protocol.hpp"

namespace {

using aploop::bench::ms_since;
using Clock = std::chrono::steady_clock;

constexpr const char* kUsage =
    "usage: epf_probe [--mode improved|reference] [--window K[xL]] [--tau T]\n"
    "                 [--no-outlier] [--no-robust] [--no-soft] [--outlier-k X] [--tau-k X]\n"
    "                 [--self-weight X] [--outlier-floor X] [--noise-sigma S]\n"
    "                 [--smooth-kernel K] [--smooth-sigma S] [--update both|noise]\n"
    "                 [--threads N] [--image NAME] [--peers] [--ablation]\n"
    "Runs the EPF on the 8 noisy 480x320 protocol photos and prints PSNR and time.\n"
    "Unset options keep the library defaults (aploop::epf::Options).\n"
    "--ablation: the given options, then each improved-mode part switched off in turn,\n"
    "as a Markdown table (mean PSNR, ms).\n"
    "example: epf_probe --mode reference --window 10 --tau 10 --peers\n";

double parse_double(std::string_view flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  aploop::require(end != text && *end == '\0' && std::isfinite(v),
                  std::string(flag) + ": not a number: " + text);
  return v;
}

int parse_int(std::string_view flag, const char* text) {
  const double v = parse_double(flag, text);
  aploop::require(v == std::floor(v), std::string(flag) + ": not an integer: " + text);
  return static_cast<int>(v);
}

std::vector<int> parse_window(const char* text) {
  std::string s(text);
  std::vector<int> w;
  std::size_t start = 0;
  for (;;) {
    const std::size_t x = s.find('x', start);
    w.push_back(parse_int("--window", s.substr(start, x - start).c_str()));
    if (x == std::string::npos) break;
    start = x + 1;
  }
  return w;
}

struct Row {
  std::string name;
  std::vector<double> psnr;  // per image
  std::vector<double> ms;    // per image
};

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

}  // namespace

int main(int argc, char** argv) try {
  aploop::epf::Options opt;
  bool peers = false;
  bool ablation = false;
  std::string only_image;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    auto value = [&]() -> const char* {
      aploop::require(i + 1 < argc, std::string(a) + ": missing value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--mode") {
      const std::string_view m = value();
      if (m == "improved" || m == "default") {
        opt.mode = aploop::epf::Mode::kImproved;
      } else if (m == "reference") {
        opt.mode = aploop::epf::Mode::kReference;
      } else {
        throw aploop::Error("--mode: expected improved or reference, got " + std::string(m));
      }
    } else if (a == "--window") {
      opt.window = parse_window(value());
    } else if (a == "--tau") {
      opt.tau = parse_double(a, value());
    } else if (a == "--no-outlier") {
      opt.outlier_stage = false;
    } else if (a == "--no-robust") {
      opt.robust_stats = false;
    } else if (a == "--no-soft") {
      opt.soft_edges = false;
    } else if (a == "--outlier-k") {
      opt.outlier_k = parse_double(a, value());
    } else if (a == "--tau-k") {
      opt.tau_k = parse_double(a, value());
    } else if (a == "--self-weight") {
      opt.self_weight = parse_double(a, value());
    } else if (a == "--outlier-floor") {
      opt.outlier_floor = parse_double(a, value());
    } else if (a == "--noise-sigma") {
      opt.noise_sigma = parse_double(a, value());
    } else if (a == "--smooth-kernel") {
      opt.smooth_kernel = parse_int(a, value());
    } else if (a == "--smooth-sigma") {
      opt.smooth_sigma = parse_double(a, value());
    } else if (a == "--update") {
      const std::string_view u = value();
      if (u == "both") {
        opt.update = aploop::epf::ReferenceUpdate::kNoiseAndNeither;
      } else if (u == "noise") {
        opt.update = aploop::epf::ReferenceUpdate::kNoiseOnly;
      } else {
        throw aploop::Error("--update: expected both or noise, got " + std::string(u));
      }
    } else if (a == "--threads") {
      opt.threads = parse_int(a, value());
    } else if (a == "--image") {
      only_image = value();
    } else if (a == "--peers") {
      peers = true;
    } else if (a == "--ablation") {
      ablation = true;
    } else {
      std::fprintf(stderr, "epf_probe: unknown argument %s\n%s", argv[i], kUsage);
      return 2;
    }
  }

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
    const auto t0 = Clock::now();
    const cv::Mat out = aploop::epf::denoise_image(p.noisy, opt, &s);
    const double ms = ms_since(t0);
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
  std::printf("%-10s %8.2f %8.2f %9.1f\n", "MEAN", mean(noisy.psnr), mean(epf.psnr), mean(epf.ms));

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
        const auto t0 = Clock::now();
        const cv::Mat out = aploop::epf::denoise_image(p.noisy, variants[v].options);
        ms.push_back(ms_since(t0));
        ps.push_back(aploop::bench::psnr(p.original, out));
      }
      if (v == 0) base = mean(ps);
      std::printf("| %s | %.2f | %+.2f | %.1f |\n", variants[v].name.c_str(), mean(ps),
                  mean(ps) - base, mean(ms));
    }
  }

  if (peers) {
    using aploop::bench::peer_bilateral;
    using aploop::bench::peer_gaussian;
    using aploop::bench::peer_median;
    using aploop::bench::peer_nlm;
    const std::vector<std::pair<std::string, std::function<cv::Mat(const cv::Mat&)>>> list = {
        {"median3", [](const cv::Mat& m) { return peer_median(m, 3); }},
        {"bilateral", [](const cv::Mat& m) { return peer_bilateral(m, 110, 5); }},
        {"gaussian", [](const cv::Mat& m) { return peer_gaussian(m, 2.0, 5); }},
        {"nlm", [](const cv::Mat& m) { return peer_nlm(m, 7, 7, 7, 21); }},
    };
    std::vector<Row> rows;
    for (const auto& [name, f] : list) {
      Row r{name, {}, {}};
      for (const auto& p : photos) {
        const auto t0 = Clock::now();
        const cv::Mat out = f(p.noisy);
        r.ms.push_back(ms_since(t0));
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
    std::printf("%-10s %8.2f", "MEAN", mean(epf.psnr));
    double best = -1e9;
    std::string best_name;
    for (const auto& r : rows) {
      std::printf(" %9.2f", mean(r.psnr));
      if (mean(r.psnr) > best) best = mean(r.psnr), best_name = r.name;
    }
    std::printf("\n%-10s %8.1f", "mean ms", mean(epf.ms));
    for (const auto& r : rows) std::printf(" %9.1f", mean(r.ms));
    std::printf("\nEPF - best peer here (%s): %+.2f dB\n", best_name.c_str(),
                mean(epf.psnr) - best);
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "epf_probe: error: %s\n", e.what());
  return 2;
}
