// epf_framerate: the thesis's frame-rate table (six image sizes, subwindow
// 10x10, averaged over 100 frames) for both EPF modes with 1 and 2 threads,
// with the thesis's CPU (naive, one thread, i7-3930K) and GPU (GTX 580)
// figures and the BM3D reference beside ours. Frames are the 8 noisy protocol
// photos resized to each size (cycled); rate = 1000 / mean ms per frame.
//
//   build/bench/epf_framerate [--frames N]

#include <cstdio>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "aploop/core/progress.hpp"
#include "aploop/core/stopwatch.hpp"
#include "aploop/epf/image.hpp"
#include "bench_cli.hpp"
#include "epf_protocol.hpp"

namespace {

namespace ab = aploop::bench;
using aploop::epf::Mode;

struct ThesisRate {
  int w, h;
  double cpu_hz, gpu_hz, bm3d_hz;  // bm3d < 0: not given
};
// ../shared/spec/results.md, EPF frame-rate table.
constexpr ThesisRate kThesis[] = {{240, 180, 2.0, 80.4, -1},  {320, 240, 1.1, 48.0, -1},
                                  {480, 320, 0.5, 23.8, 0.4}, {640, 480, 0.3, 12.4, -1},
                                  {800, 600, 0.2, 7.7, 0.1},  {1024, 768, 0.1, 4.2, 0.1}};

}  // namespace

int main(int argc, char** argv) try {
  int frames = 100;
  CLI::App app{
      "The thesis's EPF frame-rate table: six image sizes, window 10x10, both modes with 1 and "
      "2 threads, beside the thesis's CPU/GPU/BM3D figures (Markdown on stdout).",
      "epf_framerate"};
  app.add_option("--frames", frames, "Frames timed per size and configuration (mean)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.footer("example: epf_framerate --frames 100 > out/bench/epf_framerate.md");
  if (const auto code = ab::parse_command_line(app, argc, argv)) return *code;

  struct Config {
    Mode mode;
    int threads;
  };
  const Config configs[] = {
      {Mode::kReference, 1}, {Mode::kReference, 2}, {Mode::kImproved, 1}, {Mode::kImproved, 2}};
  aploop::Progress progress("epf_framerate", std::size(kThesis) * std::size(configs));

  std::vector<std::vector<double>> hz(std::size(kThesis));
  std::vector<std::vector<double>> mean_ms(std::size(kThesis));
  std::vector<std::vector<double>> cpu_per_frame(std::size(kThesis));
  for (std::size_t s = 0; s < std::size(kThesis); ++s) {
    std::vector<cv::Mat> input;
    for (auto& p : ab::load_protocol_photos({kThesis[s].w, kThesis[s].h})) input.push_back(p.noisy);
    for (const auto& c : configs) {
      aploop::epf::Options o;
      o.mode = c.mode;
      o.threads = c.threads;
      o.window = {10};
      if (c.mode == Mode::kReference) o.tau = 10;
      cv::setNumThreads(c.threads);
      cv::Mat out = aploop::epf::denoise_image(input[0], o);  // warm-up, untimed
      const aploop::Stopwatch watch;
      const double cpu0 = ab::process_cpu_ms();
      for (int f = 0; f < frames; ++f) out = aploop::epf::denoise_image(input[f % input.size()], o);
      const double ms = watch.elapsed_ms() / frames;
      cpu_per_frame[s].push_back((ab::process_cpu_ms() - cpu0) / frames);
      mean_ms[s].push_back(ms);
      hz[s].push_back(1000.0 / ms);
      progress.advance();
    }
  }
  progress.finish();

  std::printf("## EPF frame rate, subwindow 10x10, mean over %d frames [Hz]\n\n", frames);
  std::printf(
      "Thesis: EPF CPU = naive single thread on an i7-3930K 3.2 GHz, EPF GPU = GTX 580, "
      "BM3D CPU from a published review. Ours: reference mode (tau 10) and default mode "
      "(automatic tau), window 10x10, 1 and 2 threads of this machine.\n\n");
  std::printf(
      "| size | thesis EPF CPU | thesis EPF GPU | thesis BM3D CPU | reference 1 thr | "
      "reference 2 thr | default 1 thr | default 2 thr |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (std::size_t s = 0; s < std::size(kThesis); ++s) {
    const auto& t = kThesis[s];
    char bm3d[16] = "";
    if (t.bm3d_hz > 0) std::snprintf(bm3d, sizeof bm3d, "%.1f", t.bm3d_hz);
    auto rate = [](double v) {
      char b[32];
      std::snprintf(b, sizeof b, v >= 100 ? "%.0f" : "%.1f", v);
      return std::string(b);
    };
    std::printf("| %dx%d | %.1f | %.1f | %s | %s | %s | %s | %s |\n", t.w, t.h, t.cpu_hz, t.gpu_hz,
                bm3d, rate(hz[s][0]).c_str(), rate(hz[s][1]).c_str(), rate(hz[s][2]).c_str(),
                rate(hz[s][3]).c_str());
  }
  std::printf(
      "\nMean ms per frame (same runs):\n\n| size | reference 1 thr | reference 2 thr | "
      "default 1 thr | default 2 thr |\n|---|---|---|---|---|\n");
  for (std::size_t s = 0; s < std::size(kThesis); ++s) {
    std::printf("| %dx%d | %.2f | %.2f | %.2f | %.2f |\n", kThesis[s].w, kThesis[s].h,
                mean_ms[s][0], mean_ms[s][1], mean_ms[s][2], mean_ms[s][3]);
  }
  std::printf(
      "\nCPU ms per frame (process CPU time, all threads; same runs). CPU time "
      "excludes waiting for a core but not cache or memory contention, so 1000 / CPU ms (1 "
      "thread) only approximates the rate of an unloaded core:\n\n| size | reference 1 "
      "thr | reference 2 thr | default 1 thr | default 2 thr | reference 1 thr [Hz by CPU] "
      "| default 1 thr [Hz by CPU] |\n|---|---|---|---|---|---|---|\n");
  for (std::size_t s = 0; s < std::size(kThesis); ++s) {
    const auto& c = cpu_per_frame[s];
    std::printf("| %dx%d | %.2f | %.2f | %.2f | %.2f | %.1f | %.1f |\n", kThesis[s].w, kThesis[s].h,
                c[0], c[1], c[2], c[3], 1000.0 / c[0], 1000.0 / c[2]);
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "epf_framerate: error: %s\n", e.what());
  return 2;
}
