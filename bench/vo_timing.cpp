// EVO time per frame and stage on one core (issue 4), beside the thesis's
// figures (Intel i7 and Raspberry Pi) and SVO's (its paper): all frames of
// an EuRoC dataset are decoded into memory first, so disk and PNG decoding
// are not timed; OpenCV is held to one thread.
//
//   build/bench/vo_timing DATASET [--frames N] [--imu on|off] [--repeat R]
//
// For a machine-independent figure run it under callgrind with a small
// --frames and divide the instruction count by the frames (see
// docs/benchmarks.md).
#include <cstdio>
#include <cstring>
#include <iostream>
#include <opencv2/core.hpp>
#include <string>

#include "aploop/core/error.hpp"
#include "aploop/vo/dataset.hpp"
#include "aploop/vo/frame_source.hpp"
#include "aploop/vo/run.hpp"

namespace {

struct ThesisRow {
  const char* stage;
  double i7, i7_sd, pi, pi_sd;
};
// results.md, "Time per frame [ms]".
constexpr ThesisRow kThesis[] = {{"features", 2.5, 1.9, 14.3, 3.2},
                                 {"flow", 1.9, 1.2, 10.6, 2.2},
                                 {"motion", 7.8, 1.5, 33.6, 7.3},
                                 {"depth", 2.4, 0.9, 12.4, 2.8},
                                 {"ekf", 0, 0, 0, 0},
                                 {"total", 14.6, 5.5, 70.9, 15.5}};

}  // namespace

int main(int argc, char** argv) try {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0) {
    std::cout << "usage: vo_timing DATASET [--frames N] [--imu on|off] [--repeat R]\n"
                 "       [--lk-window W] [--lk-levels L] [--lk-iterations I]\n"
                 "       [--solver-iterations I] [--max-features N] [--window L]\n"
                 "       [--rotation-warp on|off]\n"
                 "example: build/bench/vo_timing out/indoor --frames 300\n";
    return argc < 2 ? 2 : 0;
  }
  std::size_t max_frames = 0;
  int repeat = 1;
  bool imu_on = true;
  // Defaults as the library's; the options let the speed/accuracy trade be measured.
  const aploop::vo::OdometryOptions defaults;
  int lk_window = defaults.tracker.window_px, lk_levels = defaults.tracker.levels;
  int lk_iterations = defaults.tracker.max_iterations;
  int solver_iterations = defaults.motion.max_iterations;
  int max_features = defaults.detector.max_features, window = defaults.window;
  bool rotation_warp = defaults.tracker.rotation_warp;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--frames") {
      max_frames = std::stoul(v);
    } else if (a == "--imu") {
      imu_on = v == "on";
    } else if (a == "--repeat") {
      repeat = std::stoi(v);
    } else if (a == "--lk-window") {
      lk_window = std::stoi(v);
    } else if (a == "--lk-levels") {
      lk_levels = std::stoi(v);
    } else if (a == "--lk-iterations") {
      lk_iterations = std::stoi(v);
    } else if (a == "--solver-iterations") {
      solver_iterations = std::stoi(v);
    } else if (a == "--max-features") {
      max_features = std::stoi(v);
    } else if (a == "--window") {
      window = std::stoi(v);
    } else if (a == "--rotation-warp") {
      rotation_warp = v == "on";
    } else {
      throw aploop::Error("vo_timing: unknown option " + a);
    }
  }
  cv::setNumThreads(1);
  const auto dataset = aploop::vo::open_euroc(argv[1]);
  aploop::vo::EurocFrameSource source(dataset);
  std::vector<aploop::vo::Frame> frames;
  while (auto f = source.next()) {
    frames.push_back(std::move(*f));
    if (max_frames && frames.size() >= max_frames) break;
  }
  aploop::vo::MemoryFrameSource memory(std::move(frames));
  aploop::vo::RunOptions options;
  options.use_imu = imu_on;
  options.odometry.tracker.window_px = lk_window;
  options.odometry.tracker.levels = lk_levels;
  options.odometry.tracker.max_iterations = lk_iterations;
  options.odometry.tracker.rotation_warp = rotation_warp;
  options.odometry.motion.max_iterations = solver_iterations;
  options.odometry.detector.max_features = max_features;
  options.odometry.window = window;
  aploop::vo::StageTimer all;
  aploop::vo::RunResult r;
  for (int k = 0; k < repeat; ++k) {
    memory.rewind();
    r = aploop::vo::run_vo(memory, *dataset.camera, dataset.T_body_cam, dataset.imu.samples,
                           options);
    for (const auto& stage : r.timer.stages()) {
      for (double ms : r.timer.samples(stage)) all.add(stage, ms);
    }
  }
  std::printf("EVO timing: %s, %zu frames x %d, %dx%d, %s, 1 thread\n", argv[1], r.frames, repeat,
              dataset.camera->width(), dataset.camera->height(),
              r.fused ? "fused with the IMU" : "VO only");
  std::printf("%-9s %8s %8s %8s %8s | %-12s %-12s\n", "stage", "median", "p10", "p90", "mean+-sd",
              "thesis i7", "thesis Pi");
  for (const auto& row : kThesis) {
    const auto s = all.stats(row.stage);
    if (s.count == 0) continue;
    std::printf("%-9s %8.3f %8.3f %8.3f %5.2f+-%-5.2f | %5.1f+-%-5.1f %5.1f+-%-5.1f\n", row.stage,
                s.median_ms, s.p10_ms, s.p90_ms, s.mean_ms, s.stddev_ms, row.i7, row.i7_sd, row.pi,
                row.pi_sd);
  }
  const auto total = all.stats("total");
  std::printf("ratio total: thesis i7 / ours = %.2f, SVO (3.04 ms, keyframes only) / ours = %.2f\n",
              14.6 / total.median_ms, 3.04 / total.median_ms);
  std::printf("goal total <= 7 ms median: %s\n", total.median_ms <= 7.0 ? "met" : "missed");
  std::printf(
      "settings: lk window %d levels %d iterations %d, solver iterations %d, features %d, "
      "window L %d\n",
      lk_window, lk_levels, lk_iterations, solver_iterations, max_features, window);
  return 0;
} catch (const std::exception& e) {
  std::cerr << "vo_timing: error: " << e.what() << "\n";
  return 2;
}
