// epf_speed: EPF speed side by side with cv::ximgproc::edgePreservingFilter,
// all in one run so that the machine's state is the same for every filter:
//  1. 480x320 RGB, one thread (Options::threads = 1 and cv::setNumThreads(1)):
//     ximgproc (d = 10, tau = 10) vs our reference mode (k = 10, tau = 10) and
//     our default mode; rounds interleave the filters so a load change on the
//     shared machine hits all of them; medians over the rounds.
//  2. 640x480 RGB with 2 threads and with 1 thread: frames/s, both modes.
//  3. The streaming 1-D filter on a synthetic 6-channel 200 Hz IMU stream:
//     samples/s, latency in samples and in ms at 200 Hz, time per push.
//  4. Time against frame size (the thesis's six sizes) and window size
//     (3, 5, 10, 15, 20) at one thread: a table and docs/img/epf_scaling.png.
// The last lines are machine-readable (issue 2):
//   [speedup_vs_ximgproc_480x320_1thread_default_own_window <ratio>]
//   speedup_vs_ximgproc_480x320_1thread_reference <ratio>
//   speedup_vs_ximgproc_480x320_1thread <ratio>      (default mode, window 10x10)
//   fps_640x480_2threads <fps>                      (default mode, window 10x10)
//   fps_640x480_1thread <fps>                       (default mode, window 10x10)
// Window 10x10 for both modes is the stated target; the default
// mode's own default window is measured too (first line, tables).
//
//   build/bench/epf_speed [--rounds N] [--quick] [--img-dir docs/img] [--no-images]

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/edgepreserving_filter.hpp>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "aploop/core/error.hpp"
#include "aploop/core/stats.hpp"
#include "aploop/core/stopwatch.hpp"
#include "aploop/epf/image.hpp"
#include "aploop/epf/stream.hpp"
#include "bench_cli.hpp"
#include "epf_protocol.hpp"

namespace {

namespace ab = aploop::bench;
using aploop::epf::Mode;
using aploop::epf::Options;

// Timing uses the window 10x10 for both modes (window = 0: the mode's
// own default window); tau: the thesis's 10 for the reference, automatic for
// the default mode. Time does not depend on tau (thesis; spec "Time").
Options make_options(Mode mode, int threads, int window = 10) {
  Options o;
  o.mode = mode;
  o.threads = threads;
  if (mode == Mode::kReference) o.tau = 10;
  if (window > 0) o.window = {window};
  return o;
}

/// Wall ms of each call of `f` on frames[i % n]: at least `min_reps` calls and
/// at least `min_ms` in total (after one untimed warm-up call).
std::vector<double> time_calls(const std::vector<cv::Mat>& frames,
                               const std::function<void(const cv::Mat&)>& f, int min_reps,
                               double min_ms) {
  f(frames.front());
  std::vector<double> ms;
  double total = 0;
  for (std::size_t i = 0; static_cast<int>(i) < min_reps || total < min_ms; ++i) {
    const aploop::Stopwatch watch;
    f(frames[i % frames.size()]);
    ms.push_back(watch.elapsed_ms());
    total += ms.back();
  }
  return ms;
}

std::vector<cv::Mat> noisy_frames(cv::Size size) {
  std::vector<cv::Mat> frames;
  for (auto& p : ab::load_protocol_photos(size)) frames.push_back(p.noisy);
  return frames;
}

struct Series {
  std::string name;
  cv::Scalar colour;
  std::vector<double> x, y;
};

// A small line plot (x, y axes from 0) with a legend, drawn with OpenCV.
cv::Mat plot(const std::string& title, const std::string& xlabel, const std::string& ylabel,
             const std::vector<Series>& series) {
  const int w = 560, h = 390, left = 70, right = 20, top = 56, bottom = 50;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  double xmax = 0, ymax = 0;
  for (const auto& s : series) {
    for (double v : s.x) xmax = std::max(xmax, v);
    for (double v : s.y) ymax = std::max(ymax, v);
  }
  // Axis ends on a "nice" value (1, 2, 2.5, 5 x 10^k) so the 4 ticks read well.
  auto nice = [](double v) {
    if (v <= 0) return 1.0;
    const double p = std::pow(10.0, std::floor(std::log10(v)));
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
      if (m * p >= v) return m * p;
    }
    return 10 * p;
  };
  xmax = nice(xmax * 1.02);
  ymax = nice(ymax * 1.05);
  auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>(left + x / xmax * (w - left - right)),
                     static_cast<int>(h - bottom - y / ymax * (h - top - bottom)));
  };
  const cv::Scalar black(0, 0, 0), grey(200, 200, 200);
  for (int i = 0; i <= 4; ++i) {
    const double yv = ymax * i / 4, xv = xmax * i / 4;
    cv::line(img, px(0, yv), px(xmax, yv), grey, 1);
    char b[32];
    std::snprintf(b, sizeof b, "%g", yv);
    cv::putText(img, b, px(0, yv) + cv::Point(-60, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1,
                cv::LINE_AA);
    std::snprintf(b, sizeof b, "%g", xv);
    cv::putText(img, b, px(xv, 0) + cv::Point(-10, 18), cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1,
                cv::LINE_AA);
  }
  cv::line(img, px(0, 0), px(xmax, 0), black, 1);
  cv::line(img, px(0, 0), px(0, ymax), black, 1);
  cv::putText(img, title, {10, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.55, black, 1, cv::LINE_AA);
  cv::putText(img, xlabel, {left + 120, h - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1,
              cv::LINE_AA);
  cv::putText(img, ylabel, {4, top - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  int ly = top + 14;
  for (const auto& s : series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      cv::circle(img, px(s.x[i], s.y[i]), 3, s.colour, cv::FILLED, cv::LINE_AA);
      if (i > 0)
        cv::line(img, px(s.x[i - 1], s.y[i - 1]), px(s.x[i], s.y[i]), s.colour, 2, cv::LINE_AA);
    }
    cv::line(img, {left + 20, ly}, {left + 45, ly}, s.colour, 2, cv::LINE_AA);
    cv::putText(img, s.name, {left + 52, ly + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1,
                cv::LINE_AA);
    ly += 18;
  }
  return img;
}

// A synthetic 6-axis IMU at 200 Hz (gyro x/y/z, accel x/y/z, all in the same
// sample units so one tau fits): slow motion, sensor noise sigma 2, and 1 %
// spikes (vibration hits, bus glitches).
std::vector<std::vector<float>> imu_stream(std::size_t n, double noise_sigma) {
  std::mt19937 rng(4242);
  std::vector<std::vector<float>> s(n, std::vector<float>(6));
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / 200.0;
    for (int c = 0; c < 6; ++c) {
      const double clean = 40.0 * std::sin(2 * std::numbers::pi * (0.3 + 0.2 * c) * t + c) +
                           (i / 1000 % 2 == 0 ? 0.0 : 25.0);  // steps: manoeuvres
      double v = clean + noise_sigma * ab::normal01(rng);
      if (ab::uniform01(rng) < 0.01) v += ab::uniform01(rng) < 0.5 ? -80 : 80;
      s[i][c] = static_cast<float>(v);
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) try {
  int rounds = 7;  // ximgproc frames (≈0.7-3 s each here)
  bool quick = false;
  std::string img_dir = "docs/img";
  bool images = true;
  CLI::App app{
      "EPF speed side by side with cv::ximgproc::edgePreservingFilter in one run: 480x320 "
      "one thread, 640x480 frame rates, the streaming IMU filter, time against frame and "
      "window size (Markdown; the last lines are machine-readable figures).",
      "epf_speed"};
  auto* rounds_option =
      app.add_option("--rounds", rounds, "Interleaved rounds of the 480x320 comparison")
          ->check(CLI::PositiveNumber)
          ->capture_default_str();
  app.add_flag("--quick", quick, "Short measurements (2 rounds unless --rounds is given)");
  app.add_option("--img-dir", img_dir, "Folder of the scaling plot")->capture_default_str();
  app.add_flag("--no-images{false}", images, "Write no figure");
  app.footer("example: epf_speed --quick --no-images | tail -5");
  if (const auto code = ab::parse_command_line(app, argc, argv)) return *code;
  if (quick && rounds_option->count() == 0) rounds = 2;
  const double min_ms = quick ? 300 : 2000;  // per measurement of our filters
  const int min_reps = quick ? 5 : 20;

  std::printf("EPF speed, one run, side by side. Hardware threads: %u, OpenCV %s.\n\n",
              std::thread::hardware_concurrency(), CV_VERSION);

  // ---- 1. 480x320, one thread, vs ximgproc ----
  cv::setNumThreads(1);
  const auto frames480 = noisy_frames({480, 320});
  const Options ref1 = make_options(Mode::kReference, 1);
  const Options def1 = make_options(Mode::kImproved, 1);
  std::vector<double> t_x, t_ref, t_def;  // wall ms
  std::vector<double> c_x, c_ref, c_def;  // process CPU ms (all threads)
  cv::Mat out;
  // Warm-ups (first-touch allocations, lazy initialisation).
  cv::ximgproc::edgePreservingFilter(frames480[0], out, 10, 10);
  out = aploop::epf::denoise_image(frames480[0], ref1);
  out = aploop::epf::denoise_image(frames480[0], def1);
  std::fprintf(stderr, "epf_speed: 480x320 side by side, %d rounds\n", rounds);
  for (int r = 0; r < rounds; ++r) {
    const cv::Mat& f = frames480[r % frames480.size()];
    aploop::Stopwatch watch;
    double cpu0 = ab::process_cpu_ms();
    cv::ximgproc::edgePreservingFilter(f, out, 10, 10);
    t_x.push_back(watch.elapsed_ms());
    c_x.push_back(ab::process_cpu_ms() - cpu0);
    // Several of ours per ximgproc frame, so each median rests on many calls.
    const double budget = std::max(200.0, min_ms / rounds);
    struct Target {
      const Options* opt;
      std::vector<double>* wall;
      std::vector<double>* cpu;
    };
    for (const Target& g : {Target{&ref1, &t_ref, &c_ref}, Target{&def1, &t_def, &c_def}}) {
      double spent = 0;
      for (int k = 0; k < 3 || spent < budget; ++k) {
        watch.restart();
        cpu0 = ab::process_cpu_ms();
        out = aploop::epf::denoise_image(frames480[(r + k) % frames480.size()], *g.opt);
        g.wall->push_back(watch.elapsed_ms());
        g.cpu->push_back(ab::process_cpu_ms() - cpu0);
        spent += g.wall->back();
      }
    }
    std::fprintf(stderr, "  round %d: ximgproc %.0f ms\n", r + 1, t_x.back());
  }
  const double mx = aploop::median(t_x), mref = aploop::median(t_ref), mdef = aploop::median(t_def);
  const double cx = aploop::median(c_x);
  std::printf("## 480x320 RGB, window 10x10, 1 thread\n\n");
  std::printf(
      "| filter | median wall ms/frame | min | max | calls | speedup vs ximgproc (wall) | "
      "median CPU ms/frame | speedup (CPU time) |\n|---|---|---|---|---|---|---|---|\n");
  auto row = [&](const char* name, const std::vector<double>& t, double med,
                 const std::vector<double>& cpu) {
    const double cmed = aploop::median(cpu);
    std::printf("| %s | %.2f | %.2f | %.2f | %zu | %.1fx | %.2f | %.1fx |\n", name, med,
                *std::min_element(t.begin(), t.end()), *std::max_element(t.begin(), t.end()),
                t.size(), mx / med, cmed, cx / cmed);
  };
  row("cv::ximgproc::edgePreservingFilter d=10 tau=10", t_x, mx, c_x);
  row("aploop reference EPF k=10 tau=10", t_ref, mref, c_ref);
  row("aploop default EPF (improved) k=10", t_def, mdef, c_def);
  double speedup_own_window = 0;
  {
    // What a user gets without setting a window, if that differs from 10x10.
    const Options own = make_options(Mode::kImproved, 1, 0);
    const auto w = own.resolved_window(2);
    if (w != std::vector<int>{10, 10}) {
      std::vector<double> cpu;
      const auto t = time_calls(
          frames480,
          [&](const cv::Mat& f) {
            const double cpu0 = ab::process_cpu_ms();
            out = aploop::epf::denoise_image(f, own);
            cpu.push_back(ab::process_cpu_ms() - cpu0);
          },
          min_reps, min_ms / 2);
      cpu.erase(cpu.begin());  // the untimed warm-up call
      const std::string name = "aploop default EPF, its default window " + std::to_string(w[0]) +
                               "x" + std::to_string(w[1]) + " (timed after the rounds)";
      row(name.c_str(), t, aploop::median(t), cpu);
      speedup_own_window = mx / aploop::median(t);
    }
  }

  // ---- 2. 640x480, 2 and 1 threads ----
  const auto frames640 = noisy_frames({640, 480});
  std::printf(
      "\n## 640x480 RGB\n\n| mode | window | threads | median ms/frame | p90 ms | fps "
      "(1000/median) |\n|---|---|---|---|---|---|\n");
  double fps_def[3] = {0, 0, 0};
  struct Config640 {
    Mode mode;
    int window;  // 0 = the mode's default
  };
  for (const Config640 c : {Config640{Mode::kReference, 10}, Config640{Mode::kImproved, 10},
                            Config640{Mode::kImproved, 0}}) {
    const Options probe = make_options(c.mode, 1, c.window);
    const auto w = probe.resolved_window(2);
    if (c.window == 0 && w == std::vector<int>{10, 10}) continue;  // already measured
    for (int threads : {2, 1}) {
      cv::setNumThreads(threads);
      const Options o = make_options(c.mode, threads, c.window);
      const auto t = time_calls(
          frames640, [&](const cv::Mat& f) { out = aploop::epf::denoise_image(f, o); }, min_reps,
          min_ms);
      const double med = aploop::median(t);
      std::printf("| %s | %dx%d%s | %d | %.2f | %.2f | %.1f |\n",
                  c.mode == Mode::kReference ? "reference" : "default", w[0], w[1],
                  c.window == 0 ? " (its default)" : "", threads, med, aploop::percentile(t, 90),
                  1000.0 / med);
      if (c.mode == Mode::kImproved && c.window == 10) fps_def[threads] = 1000.0 / med;
    }
  }
  cv::setNumThreads(1);

  // ---- 3. streaming 1-D, 6-channel IMU ----
  {
    const double noise_sigma = 2.0;
    const std::size_t n = quick ? 20'000 : 200'000;
    const auto stream = imu_stream(n, noise_sigma);
    std::printf("\n## Streaming 1-D filter, 6-channel IMU at 200 Hz (%zu samples, 1 thread)\n\n",
                n);
    std::printf(
        "| mode | window | latency [samples] | latency at 200 Hz [ms] | samples/s | "
        "median us/push | p99 us/push | max us/push |\n|---|---|---|---|---|---|---|---|\n");
    for (Mode mode : {Mode::kReference, Mode::kImproved}) {
      Options o;
      o.mode = mode;
      o.threads = 1;
      if (mode == Mode::kReference) {
        o.window = {11};
        o.tau = 30;
      }
      // The stream cannot estimate its noise from unseen data: the sensor's
      // sigma (datasheet) is given, as a robot would.
      o.noise_sigma = noise_sigma;
      aploop::epf::StreamFilter filter(6, o);
      std::vector<double> push_us;
      push_us.reserve(n);
      std::size_t outputs = 0;
      double checksum = 0;
      const aploop::Stopwatch all;
      aploop::Stopwatch one;
      for (const auto& s : stream) {
        one.restart();
        auto y = filter.push(s);
        push_us.push_back(1000.0 * one.elapsed_ms());
        if (y) {
          ++outputs;
          checksum += (*y)[0];
        }
      }
      outputs += filter.flush().size();
      const double total_ms = all.elapsed_ms();
      const auto win = o.resolved_window(1);
      std::printf("| %s | %d | %zu | %.1f | %.3g | %.2f | %.2f | %.1f |\n",
                  mode == Mode::kReference ? "reference" : "default", win.front(), filter.latency(),
                  1000.0 * static_cast<double>(filter.latency()) / 200.0,
                  static_cast<double>(n) / (total_ms / 1000.0), aploop::median(push_us),
                  aploop::percentile(push_us, 99),
                  *std::max_element(push_us.begin(), push_us.end()));
      aploop::require(outputs == n, "stream filter returned " + std::to_string(outputs) +
                                        " samples for " + std::to_string(n) + " pushed");
      (void)checksum;
    }
    std::printf(
        "\nsamples/s counts 6-channel samples (wall time of push() over the whole stream, "
        "including the timers); latency = StreamFilter::latency().\n");
  }

  // ---- 4. scaling with frame size and window size (1 thread) ----
  const std::vector<cv::Size> sizes = {{240, 180}, {320, 240}, {480, 320},
                                       {640, 480}, {800, 600}, {1024, 768}};
  std::vector<Series> size_series = {{"reference", cv::Scalar(200, 80, 0), {}, {}},
                                     {"default", cv::Scalar(0, 0, 220), {}, {}}};
  std::printf(
      "\n## Time against frame size (window 10x10, 1 thread)\n\n| size | megapixels | reference ms "
      "| reference ns/pixel | "
      "default ms | default ns/pixel |\n|---|---|---|---|---|---|\n");
  for (const auto& size : sizes) {
    const auto frames = noisy_frames(size);
    const double mp = size.area() / 1e6;
    double med[2];
    int i = 0;
    for (Mode mode : {Mode::kReference, Mode::kImproved}) {
      const Options o = make_options(mode, 1);
      med[i] = aploop::median(time_calls(
          frames, [&](const cv::Mat& f) { out = aploop::epf::denoise_image(f, o); }, quick ? 3 : 10,
          quick ? 100 : 600));
      size_series[i].x.push_back(mp);
      size_series[i].y.push_back(med[i]);
      ++i;
    }
    std::printf("| %dx%d | %.3f | %.2f | %.1f | %.2f | %.1f |\n", size.width, size.height, mp,
                med[0], med[0] / mp, med[1], med[1] / mp);
  }
  std::vector<Series> window_series = {{"reference", cv::Scalar(200, 80, 0), {}, {}},
                                       {"default", cv::Scalar(0, 0, 220), {}, {}}};
  std::printf(
      "\n## Time against window size (480x320, 1 thread)\n\n| window | reference ms | "
      "default ms |\n|---|---|---|\n");
  for (int k : {3, 5, 10, 15, 20}) {
    double med[2];
    int i = 0;
    for (Mode mode : {Mode::kReference, Mode::kImproved}) {
      const Options o = make_options(mode, 1, k);
      med[i] = aploop::median(time_calls(
          frames480, [&](const cv::Mat& f) { out = aploop::epf::denoise_image(f, o); },
          quick ? 3 : 10, quick ? 100 : 600));
      window_series[i].x.push_back(k);
      window_series[i].y.push_back(med[i]);
      ++i;
    }
    std::printf("| %dx%d | %.2f | %.2f |\n", k, k, med[0], med[1]);
  }
  if (images) {
    cv::Mat a =
        plot("EPF time vs frame size (window 10, 1 thread)", "megapixels", "ms/frame", size_series);
    cv::Mat b = plot("EPF time vs window size (480x320, 1 thread)", "window k (k x k)", "ms/frame",
                     window_series);
    cv::Mat both;
    cv::hconcat(a, b, both);
    const auto path = std::filesystem::path(img_dir) / "epf_scaling.png";
    ab::write_png(path, both);
    std::printf("\nScaling plot: `%s`\n", path.c_str());
  }

  // ---- machine-readable summary (last lines) ----
  std::printf("\n");
  if (speedup_own_window > 0) {
    std::printf("speedup_vs_ximgproc_480x320_1thread_default_own_window %.1f\n",
                speedup_own_window);
  }
  std::printf("speedup_vs_ximgproc_480x320_1thread_cputime_reference %.1f\n",
              cx / aploop::median(c_ref));
  std::printf("speedup_vs_ximgproc_480x320_1thread_cputime %.1f\n", cx / aploop::median(c_def));
  std::printf("speedup_vs_ximgproc_480x320_1thread_reference %.1f\n", mx / mref);
  std::printf("speedup_vs_ximgproc_480x320_1thread %.1f\n", mx / mdef);
  std::printf("fps_640x480_2threads %.1f\n", fps_def[2]);
  std::printf("fps_640x480_1thread %.1f\n", fps_def[1]);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "epf_speed: error: %s\n", e.what());
  return 2;
}
