// Speed of the camera models (project / unproject with Jacobians) and of the
// renderer (frames per second at the camera's resolution; cata480 = 480x480).
// Run: build/bench/camera_sim_bench [--benchmark_filter=Render]
#include <benchmark/benchmark.h>

#include <random>

#include "aploop/camera/catalog.hpp"
#include "aploop/sim/renderer.hpp"
#include "aploop/sim/scene_catalog.hpp"

namespace {

const std::vector<std::string>& names() {
  static const auto n = aploop::camera::camera_names();
  return n;
}

void BM_Project(benchmark::State& state) {
  const auto cam = aploop::camera::make_camera(names()[state.range(0)]);
  std::mt19937 rng(1);
  std::normal_distribution<double> g;
  std::vector<Eigen::Vector3d> pts(4096);
  for (auto& p : pts) p = {g(rng), g(rng), g(rng)};
  aploop::camera::JacobianPixelPoint J;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cam.model->project(pts[i++ & 4095], &J));
  }
  state.SetLabel(cam.name);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Project)->DenseRange(0, 5);

void BM_Unproject(benchmark::State& state) {
  const auto cam = aploop::camera::make_camera(names()[state.range(0)]);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0, cam.model->width() - 1),
      v(0, cam.model->height() - 1);
  std::vector<Eigen::Vector2d> px(4096);
  for (auto& p : px) p = {u(rng), v(rng)};
  aploop::camera::JacobianBearingPixel J;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cam.model->unproject(px[i++ & 4095], &J));
  }
  state.SetLabel(cam.name);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Unproject)->DenseRange(0, 5);

// Args: scene index (0 indoor, 1 office, 2 urban-canyon), threads, supersampling.
void BM_RenderCata480(benchmark::State& state) {
  static const char* scenes[] = {"indoor", "office", "urban-canyon"};
  const auto spec = aploop::sim::make_scene(scenes[state.range(0)], aploop::sim::Preset::kShort, 1);
  const aploop::sim::FlightTrajectory traj(spec.design, spec.duration);
  const auto cam = aploop::camera::make_camera("cata480");
  aploop::sim::RenderOptions o;
  o.threads = static_cast<int>(state.range(1));
  o.supersampling = static_cast<int>(state.range(2));
  const aploop::sim::Renderer renderer(spec.scene, cam, o);
  std::size_t k = 0;
  for (auto _ : state) {
    const double t = std::fmod(0.1 * k, spec.duration);
    benchmark::DoNotOptimize(renderer.render(traj, t, k++));
  }
  state.SetLabel(std::string(scenes[state.range(0)]) +
                 " 480x480 threads=" + std::to_string(state.range(1)) +
                 " ss=" + std::to_string(state.range(2)) + "x" + std::to_string(state.range(2)));
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderCata480)
    ->ArgsProduct({{0, 1, 2}, {1, 2}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

// Adaptive vs full anti-aliasing, 2x2, one thread. Args: scene, threshold in %.
void BM_RenderAdaptiveAA(benchmark::State& state) {
  static const char* scenes[] = {"indoor", "office", "urban-canyon"};
  const auto spec = aploop::sim::make_scene(scenes[state.range(0)], aploop::sim::Preset::kShort, 1);
  const aploop::sim::FlightTrajectory traj(spec.design, spec.duration);
  const auto cam = aploop::camera::make_camera("cata480");
  aploop::sim::RenderOptions o;
  o.threads = 1;
  o.adaptive_threshold = state.range(1) / 100.0;
  const aploop::sim::Renderer renderer(spec.scene, cam, o);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(renderer.render(traj, std::fmod(0.1 * k, spec.duration), k));
    ++k;
  }
  state.SetLabel(std::string(scenes[state.range(0)]) +
                 " aa-threshold=" + std::to_string(o.adaptive_threshold));
}
BENCHMARK(BM_RenderAdaptiveAA)
    ->ArgsProduct({{0, 1, 2}, {0, 3}})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
