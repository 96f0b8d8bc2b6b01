// aploop sim: render a synthetic flight into an EuRoC dataset folder;
// aploop sim tabletop: render a tabletop world as RGB-D views with exact
// ground truth (docs/tabletop.md).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "aploop/camera/calibration_io.hpp"
#include "aploop/camera/catalog.hpp"
#include "aploop/core/error.hpp"
#include "aploop/core/image_io.hpp"
#include "aploop/core/output.hpp"
#include "aploop/core/text.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/sim/euroc_writer.hpp"
#include "aploop/sim/scene_catalog.hpp"
#include "aploop/sim/tabletop_catalog.hpp"
#include "aploop/sim/tabletop_dataset.hpp"
#include "command.hpp"

namespace aploop::cli::cmd_sim {
namespace {

struct SimArgs {
  std::string scene = "indoor", camera = "cata480", preset = "short", out, noise = "none";
  unsigned seed = 1;
  // Set only when given (their options' count() says so): NaN and negative
  // values reach validation instead of meaning "not given".
  double duration = 0.0, gaussian = 0.0, salt_pepper = 0.0, snapshot = 0.0;
  double blur = 0.0, exposure = 0.0;
  int supersampling = 2, threads = 0;
  bool depth = false, overwrite = false, quiet = false, list = false, ideal_imu = false;
  bool no_images = false;
  aploop::sim::ImuNoise imu;
  double aa_threshold = aploop::sim::RenderOptions{}.adaptive_threshold;
};

struct TabletopArgs {
  std::string world, out;
  std::uint64_t seed = 1;
  int views = 10, threads = 0;
  double noise = 1.0, sweep = 0.10;
  std::size_t directions = aploop::kDefaultDirectionCount;
  bool ascii = false, overwrite = false, no_access = false;
};

CLI::App* setup_tabletop(CLI::App& sim) {
  auto a = std::make_shared<TabletopArgs>();
  auto* cmd = sim.add_subcommand(
      "tabletop", "Render a tabletop world as RGB-D views (PCD, PLY, PNG) with exact ground truth");
  cmd->footer("Worlds: " + join(aploop::sim::tabletop_world_names()) +
              ", random (seeded), or a world file (aploop.tabletop/1 JSON)\n"
              "Example: aploop sim tabletop --world geo1 --seed 1 --views 10 --noise 1 "
              "--out out/geo1");
  cmd->add_option("--world", a->world, "World name, 'random' or a world file")->required();
  cmd->add_option("--seed", a->seed, "Seed of the random world, the view jitter and the noise")
      ->capture_default_str();
  cmd->add_option("--views", a->views, "Number of front-facing views")->capture_default_str();
  cmd->add_option("--noise", a->noise,
                  "Depth noise factor: 0 ideal, 1 the Xtion/Kinect model, 2 twice")
      ->capture_default_str();
  cmd->add_option("--directions", a->directions, "Access sets: directions of the Fibonacci lattice")
      ->capture_default_str();
  cmd->add_option("--sweep", a->sweep, "Access sets: how far each object is moved [m]")
      ->capture_default_str();
  cmd->add_flag("--no-access", a->no_access, "Skip the access sets (touching and supports only)");
  cmd->add_option("--threads", a->threads, "Workers (0 = all cores)")->capture_default_str();
  cmd->add_flag("--ascii", a->ascii, "Write the PCD files as ASCII instead of binary");
  cmd->add_flag("--overwrite", a->overwrite, "Replace an existing output folder written by aploop");
  cmd->add_option("--out", a->out, "Output folder")->required();
  cmd->callback([a]() {
    aploop::sim::TabletopDatasetOptions o;
    o.seed = a->seed;
    o.views.count = a->views;
    o.render.noise.factor = a->noise;
    o.render.threads = a->threads;
    o.truth.directions = a->directions;
    o.truth.sweep_distance = a->sweep;
    o.truth.nearby_distance = a->sweep;
    o.truth.sweep_step = std::min(o.truth.sweep_step, a->sweep);
    o.truth.threads = a->threads;
    o.truth.access_sets = !a->no_access;
    o.ascii = a->ascii;
    o.overwrite = a->overwrite;
    aploop::require_valid(o.validate("sim tabletop"));
    aploop::check_output_folder(a->out, {{}, a->overwrite});
    const auto world = aploop::sim::resolve_tabletop_world(a->world, a->seed);
    if (std::filesystem::exists(a->world)) o.inputs.push_back(a->world);
    const auto s = aploop::sim::write_tabletop_dataset(world, o, a->out);
    std::cout << "wrote " << a->out << ": " << s.views << " views of " << world.objects.size()
              << " objects, " << static_cast<long>(s.mean_valid_points) << " points per view, "
              << static_cast<long>(std::lround(s.render_ms_per_view))
              << " ms per view; truth: " << s.touching << " touching pairs, " << s.supports
              << " supports, " << s.access_pairs << " access sets in "
              << static_cast<long>(std::lround(1000 * s.access_seconds)) << " ms\n";
  });
  return cmd;
}

void setup_sim(CLI::App& app, aploop::cli::Context& /*ctx*/) {
  auto a = std::make_shared<SimArgs>();
  auto* cmd =
      app.add_subcommand("sim", "Render a synthetic catadioptric flight as an EuRoC dataset");
  cmd->footer(
      "Scenes: " + join(aploop::sim::scene_names()) +
      "\nCameras: " + join(aploop::camera::camera_names()) +
      "\nNoise presets: none, low (sigma 2, no s&p), epf (sigma 5 + 4 % salt and pepper)\n"
      "Example: aploop sim --scene indoor --camera cata480 --preset short --out out/indoor");
  cmd->add_option("--scene", a->scene, "Scene name")->capture_default_str();
  cmd->add_option("--camera", a->camera, "Camera name")->capture_default_str();
  cmd->add_option("--preset", a->preset, "short (a few seconds) or full")->capture_default_str();
  cmd->add_option("--seed", a->seed, "Seed of IMU noise, image noise and flight wobble")
      ->capture_default_str();
  cmd->add_option("--noise", a->noise, "Image noise preset: none, low, epf")->capture_default_str();
  auto* gaussian = cmd->add_option("--gaussian", a->gaussian,
                                   "Gaussian image noise sigma [grey levels] (overrides --noise)");
  auto* salt_pepper = cmd->add_option("--salt-pepper", a->salt_pepper,
                                      "Salt-and-pepper fraction (overrides --noise)");
  cmd->add_option("--motion-blur", a->blur, "Shutter time for motion blur [s] (0 = off)")
      ->capture_default_str();
  cmd->add_option("--exposure", a->exposure, "Exposure change amplitude (gain 1 +- A)")
      ->capture_default_str();
  auto* duration =
      cmd->add_option("--duration", a->duration, "Flight time [s] (default: the preset's)");
  cmd->add_option("--aa-threshold", a->aa_threshold,
                  "Adaptive anti-aliasing: supersample where neighbours differ by more than this "
                  "(0..1 radiance; 0 = every pixel)")
      ->capture_default_str();
  cmd->add_option("--supersampling", a->supersampling, "n x n samples per pixel")
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "Render threads (0 = all cores)")->capture_default_str();
  cmd->add_flag("--depth", a->depth, "Also write depth images (mav0/depth0, float TIFF, metres)");
  cmd->add_option("--gyro-noise", a->imu.gyro_noise_density, "Gyro noise density [rad/s/sqrt(Hz)]")
      ->capture_default_str();
  cmd->add_option("--gyro-walk", a->imu.gyro_random_walk,
                  "Gyro bias random walk [rad/s^2/sqrt(Hz)]")
      ->capture_default_str();
  cmd->add_option("--accel-noise", a->imu.accel_noise_density,
                  "Accelerometer noise density [m/s^2/sqrt(Hz)]")
      ->capture_default_str();
  cmd->add_option("--accel-walk", a->imu.accel_random_walk,
                  "Accelerometer bias random walk [m/s^3/sqrt(Hz)]")
      ->capture_default_str();
  cmd->add_flag("--ideal-imu", a->ideal_imu, "No IMU noise and no biases");
  cmd->add_flag("--no-images", a->no_images,
                "Write only the ground truth and the IMU (no rendering)");
  cmd->add_flag("--overwrite", a->overwrite, "Replace an existing output folder");
  cmd->add_flag("--quiet", a->quiet, "No progress output");
  cmd->add_flag("--list", a->list, "List scenes and cameras and exit");
  auto* snapshot = cmd->add_option(
      "--snapshot", a->snapshot,
      "Render only the frame at this flight time [s] and write it to --out (a .png file)");
  cmd->add_option("--out", a->out, "Output dataset folder");
  auto* tabletop = setup_tabletop(*cmd);
  cmd->callback([a, gaussian, salt_pepper, duration, snapshot, tabletop]() {
    if (tabletop->parsed()) return;  // `aploop sim tabletop` did the work
    if (a->list) {
      for (const auto& n : aploop::sim::scene_names()) {
        const auto s = aploop::sim::make_scene(n, aploop::sim::Preset::kFull, 1, false);
        std::cout << "scene  " << n << ": " << s.description << " (" << s.design_duration << " s, "
                  << s.design_length_m << " m)\n";
      }
      for (const auto& n : aploop::camera::camera_names()) {
        std::cout << "camera " << n << ": " << aploop::camera::make_camera(n).description << "\n";
      }
      return;
    }
    aploop::require(!a->out.empty(), "sim: --out is required");
    const auto scenes = aploop::sim::scene_names();
    aploop::require(std::find(scenes.begin(), scenes.end(), a->scene) != scenes.end(), [&] {
      return "sim: --scene '" + a->scene + "': unknown scene (known: " + join(scenes) + ")";
    });
    const auto cameras = aploop::camera::camera_names();
    aploop::require(std::find(cameras.begin(), cameras.end(), a->camera) != cameras.end(), [&] {
      return "sim: --camera '" + a->camera + "': unknown camera (known: " + join(cameras) + ")";
    });
    const auto preset = aploop::sim::parse_preset(a->preset);
    const auto camera = aploop::camera::make_camera(a->camera);
    // Validate the cheap options before building the scene.
    aploop::sim::DatasetOptions o;
    o.seed = a->seed;
    o.overwrite = a->overwrite;
    o.images = !a->no_images;
    o.quiet = a->quiet;
    if (duration->count() > 0) o.duration = a->duration;
    if (a->noise == "low") {
      o.render.gaussian_sigma = 2.0;
    } else if (a->noise == "epf") {
      o.render.gaussian_sigma = 5.0;
      o.render.salt_pepper = 0.04;
    } else {
      aploop::require(a->noise == "none",
                      "sim: unknown --noise '" + a->noise + "' (none, low, epf)");
    }
    if (gaussian->count() > 0) o.render.gaussian_sigma = a->gaussian;
    if (salt_pepper->count() > 0) o.render.salt_pepper = a->salt_pepper;
    o.render.exposure_time = a->blur;
    o.render.exposure_amplitude = a->exposure;
    o.render.supersampling = a->supersampling;
    o.render.adaptive_threshold = a->aa_threshold;
    o.render.threads = a->threads;
    o.render.depth = a->depth;
    o.imu = a->ideal_imu ? aploop::sim::ImuNoise::none() : a->imu;
    aploop::require_valid(o.validate());
    const auto spec = aploop::sim::make_scene(a->scene, preset, a->seed, !a->no_images);
    if (spec.used_procedural_fallback) {
      std::cerr
          << "aploop sim: note: opencv-doc sample images missing, using procedural textures\n";
    }
    if (snapshot->count() > 0) {
      aploop::require(a->snapshot >= 0 && a->snapshot <= spec.duration, [&] {
        return "sim: --snapshot = " + aploop::format_value(a->snapshot) +
               ": must lie within the flight [0, " + aploop::format_value(spec.duration) + "] s";
      });
      aploop::require(std::filesystem::path(a->out).extension() == ".png",
                      "sim: --snapshot writes a .png file");
      aploop::check_output_file(a->out, {});
      const aploop::sim::FlightTrajectory traj(spec.design, spec.duration);
      const aploop::sim::Renderer renderer(spec.scene, camera, o.render);
      const auto frame = renderer.render(traj, a->snapshot, 0);
      aploop::write_image(a->out, frame.image);
      std::cout << "wrote " << a->out << "\n";
      return;
    }
    const auto summary = aploop::sim::write_euroc_dataset(spec, camera, o, a->out);
    std::cout << "wrote " << a->out << ": " << summary.frames << " frames, " << summary.imu_samples
              << " IMU samples, " << summary.duration_s << " s, " << summary.path_length_m << " m, "
              << summary.frames_per_second << " frames/s rendered\n";
  });
}

}  // namespace

APLOOP_COMMAND("sim", setup_sim);

}  // namespace aploop::cli::cmd_sim
