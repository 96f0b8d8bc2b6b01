// EKF cost (Google Benchmark): one IMU propagation step, and one 1 ms hold
// step plus a VO update, on the office figure-of-eight flight's 200 Hz IMU.
// The budget is 5000 us per sample at 200 Hz; moved here from a timed unit
// test (src/vo/ekf_test.cpp keeps the correctness side).
//   build/bench/ekf_bench                  # both, microseconds per call
//   build/bench/ekf_bench --benchmark_filter=Propagate
#include <benchmark/benchmark.h>

#include <vector>

#include "aploop/sim/imu.hpp"
#include "aploop/sim/scene_catalog.hpp"
#include "aploop/vo/ekf.hpp"

namespace {

using namespace aploop;

struct Flight {
  sim::FlightTrajectory traj;
  std::vector<vo::ImuSample> imu;
};

const Flight& office_flight() {
  static const Flight f = [] {
    const auto spec = sim::make_scene("office", sim::Preset::kFull, 4, false);
    Flight out{sim::FlightTrajectory(spec.design, spec.duration), {}};
    for (const auto& m : sim::synthesize_imu(out.traj, 200.0, sim::ImuNoise{}, 6))
      out.imu.push_back({m.t, m.gyro, m.accel});
    return out;
  }();
  return f;
}

vo::Ekf started(const Flight& f) {
  vo::Ekf ekf;
  ekf.initialise(0.0, Eigen::Quaterniond(f.traj.attitude(0)), f.traj.position(0),
                 Eigen::Vector3d::Zero(), 1.0);
  return ekf;
}

// One iteration = one pass over the flight's IMU samples; the rate is per sample.
void BM_EkfPropagateImuSample(benchmark::State& state) {
  const Flight& f = office_flight();
  for (auto _ : state) {
    state.PauseTiming();
    vo::Ekf ekf = started(f);
    state.ResumeTiming();
    for (const auto& m : f.imu) benchmark::DoNotOptimize(ekf.propagate(m));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * f.imu.size()));
}
BENCHMARK(BM_EkfPropagateImuSample)->Unit(benchmark::kMillisecond);

// One iteration = a 1 ms hold step and an (uninformative, always accepted) VO update.
void BM_EkfHoldStepAndVoUpdate(benchmark::State& state) {
  vo::Ekf ekf = started(office_flight());
  ekf.reclone();
  vo::VoMotion z;
  z.t_prev = ekf.clone_time();
  z.covariance *= 1e6;
  for (auto _ : state) {
    z.t = z.t_prev + 1e-3;
    ekf.propagate_to(z.t);
    benchmark::DoNotOptimize(ekf.update(z));
    z.t_prev = z.t;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EkfHoldStepAndVoUpdate)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
