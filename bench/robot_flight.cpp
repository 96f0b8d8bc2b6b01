// Closed-loop flights of the simulated FlyPi: the cascaded controller and
// mixer on sim's quadrotor model, closed on the PoseImuFilter's estimate
// (IMU at 200 Hz + pose fixes at 30 Hz with noise and latency), flying sim's
// designed paths: the 2 m line, the 2 m circle with heading, and the
// office's 19.4 m figure-of-eight (take-off and landing at the start).
// Prints tracking RMSE/max against the intended path, the landing error
// (true landing point vs true start), the estimate's error and the time of a
// control step (estimate read + cascade + mixer), p50/p99.
// With --evo the estimate is the EvoEkf's from EVO on frames rendered at the
// true pose (cata480, 30 Hz, each fused --pose-latency after its exposure):
// the flight on EVO without the real-time graph's scheduling (deterministic).
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "aploop/camera/catalog.hpp"
#include "aploop/core/output.hpp"
#include "aploop/core/stats.hpp"
#include "aploop/eval/trajectory.hpp"
#include "aploop/robot/sim_flight.hpp"
#include "aploop/sim/renderer.hpp"
#include "aploop/sim/scene_catalog.hpp"
#include "bench_cli.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Closed-loop flights of the simulated FlyPi on its own estimate", "robot_flight"};
  aploop::robot::SimFlightOptions options;
  std::string out;
  std::vector<std::string> scenes{"line", "circle-heading", "office"};
  app.add_option("--scenes", scenes, "sim scenes whose designed flight is flown")
      ->capture_default_str();
  app.add_option("--pose-sigma", options.pose_sigma_m, "Pose fix noise [m]")->capture_default_str();
  app.add_option("--pose-latency", options.pose_latency_s, "Pose fix latency [s]")
      ->capture_default_str();
  app.add_option("--seed", options.seed, "Noise seed")->capture_default_str();
  app.add_option("--out", out, "Write <scene>_{truth,estimate,intended}.tum here");
  bool evo = false;
  app.add_flag("--evo", evo, "Fly on EVO + EKF (rendered frames) instead of pose fixes");
  app.footer(
      "Example: build/bench/robot_flight --pose-latency 0.04 --out out/flights\n"
      "         build/bench/robot_flight --evo --scenes office --pose-latency 0.03");
  if (auto code = aploop::bench::parse_command_line(app, argc, argv)) return *code;

  std::printf("%s %.0f Hz sigma %.3f m latency %.3f s, IMU %.0f Hz, control %.0f Hz\n",
              evo ? "EVO on rendered frames" : "pose fixes", options.pose_rate_hz,
              evo ? 0.0 : options.pose_sigma_m, options.pose_latency_s, options.imu_rate_hz,
              options.control_rate_hz);
  const aploop::camera::MountedCamera camera = aploop::camera::make_camera("cata480");
  std::printf("%-15s %7s %6s %9s %9s %9s %9s %9s %9s %7s\n", "scene", "len m", "s", "track rms",
              "track max", "landing", "est rms", "step p50", "step p99", "min V");
  std::unique_ptr<aploop::StagedFolder> folder;
  if (!out.empty()) folder = std::make_unique<aploop::StagedFolder>(out, aploop::OutputRules{});
  for (const std::string& name : scenes) {
    const auto spec = aploop::sim::make_scene(name, aploop::sim::Preset::kFull, 0, evo);
    const aploop::sim::FlightTrajectory path(spec.design, spec.duration);
    std::unique_ptr<aploop::sim::Renderer> renderer;
    aploop::robot::SimFlightOptions o = options;
    if (evo) {
      aploop::sim::RenderOptions ro;
      ro.supersampling = 1;
      ro.threads = 1;
      renderer = std::make_unique<aploop::sim::Renderer>(spec.scene, camera, ro);
      o.renderer = renderer.get();
      o.camera = &camera;
    }
    const aploop::robot::SimFlightResult r = aploop::robot::fly(path, o);
    std::printf("%-15s %7.2f %6.1f %8.3fm %8.3fm %8.3fm %8.3fm %7.1fus %7.1fus %7.2f\n",
                name.c_str(), path.path_length(), path.duration(), r.tracking_rmse_m,
                r.tracking_max_m, r.landing_error_m, r.estimate_rmse_m,
                aploop::percentile(r.control_step_s, 50) * 1e6,
                aploop::percentile(r.control_step_s, 99) * 1e6, r.min_voltage);
    if (r.evo)
      std::printf(
          "  EVO + EKF: estimate at landing %.3f m from the truth, %ld motions fused, %ld "
          "gated, %ld segments, scale %.3f%s\n",
          r.landing_estimate_error_m, r.evo->motions_fused, r.evo->motions_gated, r.evo->segments,
          r.evo_scale, r.landing_since ? ", LANDED EARLY" : "");
    if (folder) {
      const auto write = [&](const char* what, const aploop::eval::Trajectory& t) {
        aploop::write_text_atomically(folder->path() / (name + "_" + what + ".tum"),
                                      aploop::eval::format_tum(t));
      };
      write("truth", r.truth);
      write("estimate", r.estimate);
      write("intended", r.intended);
    }
  }
  if (folder) folder->commit();
  return 0;
}
