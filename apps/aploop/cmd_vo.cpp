// aploop vo run: EVO visual odometry (+ IMU fusion) over a dataset, an image
// folder or a live camera; writes the trajectory, the point cloud, per-stage
// timing and, with ground truth, the evaluation.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "aploop/camera/calibration_io.hpp"
#include "aploop/core/error.hpp"
#include "aploop/core/output.hpp"
#include "aploop/core/progress.hpp"
#include "aploop/eval/metrics.hpp"
#include "aploop/eval/report.hpp"
#include "aploop/vo/dataset.hpp"
#include "aploop/vo/frame_source.hpp"
#include "aploop/vo/point_cloud.hpp"
#include "aploop/vo/run.hpp"
#include "command.hpp"
// --mcap writes through the fleet's recorder; a build without the fleet
// module (the Raspberry Pi build) refuses --mcap.
#if APLOOP_CLI_FLEET
#include "aploop/fleet/ros2_bag.hpp"
#include "aploop/fleet/ros2_convert.hpp"
#endif

namespace fs = std::filesystem;

namespace aploop::cli::cmd_vo {
namespace {

struct VoArgs {
  std::string dataset, images, video, camera, imu = "on", estimator = "ekf", out;
  double rate = 0;
  int max_features = 200, window = 5;
  bool denoise = false, overwrite = false, quiet = false, gyro_prior = false, mcap = false;
};

// The stages of timing.json and report.md, in pipeline order.
constexpr const char* kStages[] = {"features", "flow", "motion", "depth", "ekf", "epf", "total"};

std::string timing_json(const aploop::vo::StageTimer& timer) {
  nlohmann::ordered_json j;
  for (const std::string stage : kStages) {
    const auto s = timer.stats(stage);
    if (s.count == 0 && stage == "epf") continue;  // ekf stays (0 ms when VO only)
    j[stage] = s.median_ms;
  }
  j["detail"] = nlohmann::ordered_json::parse(timer.to_json());
  j["unit"] = "median milliseconds per frame (wall clock)";
  return j.dump(2) + "\n";
}

#if APLOOP_CLI_FLEET
// run.mcap (--mcap): the run as a ROS 2 recording, in time order, for
// Foxglove / ros2 bag: /imu (sensor_msgs/Imu), /evo/pose and /tf (the
// output trajectory in "world"), /evo/vo_pose (the VO poses, when fused),
// /groundtruth/pose, and /evo/points (the final cloud, at the last pose).
void write_recording(const fs::path& path, const aploop::vo::RunResult& r,
                     const std::vector<aploop::vo::ImuSample>& imu,
                     const std::optional<aploop::eval::Trajectory>& truth) {
  using namespace aploop::fleet;
  struct Sample {
    double t;
    std::string topic;
    std::string_view type;
    std::vector<std::uint8_t> cdr;
  };
  std::vector<Sample> samples;
  auto add = [&samples](double t, std::string topic, const auto& m) {
    samples.push_back(
        {t, std::move(topic), ros2_type_name<std::decay_t<decltype(m)>>().ros, to_cdr(m)});
  };
  for (const auto& s : imu) {
    msg::Imu m;
    m.header = {to_ros_time(s.t), "imu"};
    m.orientation_covariance[0] = -1.0;  // no orientation estimate (sensor_msgs/Imu convention)
    m.angular_velocity = {s.gyro.x(), s.gyro.y(), s.gyro.z()};
    m.linear_acceleration = {s.accel.x(), s.accel.y(), s.accel.z()};
    add(s.t, "/imu", m);
  }
  auto poses = [&](const aploop::eval::Trajectory& tr, const std::string& topic,
                   const std::string& frame, bool tf) {
    for (std::size_t i = 0; i < tr.size(); ++i) {
      const msg::Header h{to_ros_time(tr.stamps[i]), frame};
      add(tr.stamps[i], topic, msg::PoseStamped{h, to_ros_pose(tr.poses[i])});
      if (tf)
        add(tr.stamps[i], "/tf", msg::TFMessage{{{h, "evo_body", to_ros_transform(tr.poses[i])}}});
    }
  };
  poses(r.trajectory, "/evo/pose", "world", true);
  if (r.fused) poses(r.vo_trajectory, "/evo/vo_pose", "vo_world", false);
  if (truth) poses(*truth, "/groundtruth/pose", "world", false);
  if (!r.trajectory.empty()) {
    std::vector<Eigen::Vector3d> points;
    points.reserve(r.cloud.points.size());
    for (const auto& p : r.cloud.points) points.push_back(p.position);
    const double t = r.trajectory.stamps.back();
    add(t, "/evo/points", to_point_cloud2(points, {to_ros_time(t), "world"}));
  }
  std::stable_sort(samples.begin(), samples.end(),
                   [](const Sample& a, const Sample& b) { return a.t < b.t; });
  Ros2BagWriter bag(path);
  for (const auto& s : samples) {
    bag.write_cdr(s.topic, s.type, s.cdr, to_nanoseconds(to_ros_time(std::max(s.t, 0.0))));
  }
  bag.close();
}
#endif

std::string report_markdown(const VoArgs& args, const aploop::vo::RunResult& r,
                            const std::optional<aploop::eval::EvalResult>& e) {
  std::ostringstream md;
  md << "# EVO run\n\n";
  md << "- input: "
     << (!args.dataset.empty()  ? args.dataset
         : !args.images.empty() ? args.images
                                : "camera " + args.video)
     << "\n";
  md << "- mode: " << (r.fused ? "fused VO + IMU (EKF), metric" : "VO only, VO units") << "\n";
  md << "- frames: " << r.frames << " (used " << r.counters.frames << ", skipped "
     << r.counters.skipped_stamp << " for their stamp, " << r.counters.skipped_image
     << " unusable images)\n";
  md << "- initialisations: " << r.counters.initialisations << ", tracking losses "
     << r.counters.losses << "\n";
  md << "- poses: " << r.trajectory.size() << ", points: " << r.cloud.points.size() << "\n";
  if (r.fused) {
    md << "- final scale: " << r.final_scale
       << " m per VO unit; EKF: " << r.ekf_counters.vo_accepted << " VO motions fused, "
       << r.ekf_counters.vo_gated << " gated, " << r.ekf_counters.imu_rejected()
       << " IMU samples rejected, " << r.ekf_counters.imu_gaps << " IMU gaps\n";
  }
  md << "\n## Timing (ms per frame)\n\n| stage | median | p10 | p90 |\n|---|---|---|---|\n";
  for (const std::string stage : kStages) {
    const auto s = r.timer.stats(stage);
    if (s.count == 0) continue;
    md << "| " << stage << " | " << s.median_ms << " | " << s.p10_ms << " | " << s.p90_ms << " |\n";
  }
  if (e) {
    md << "\n## Against ground truth\n\n" << aploop::eval::format_markdown(*e);
    md << "\n![top view](top_view.png)\n\n![error over distance](error_over_distance.png)\n";
  }
  if (!r.events.empty()) {
    md << "\n## Events\n\n";
    std::size_t shown = 0;
    for (const auto& ev : r.events) {
      if (++shown > 50) {
        md << "- ... " << r.events.size() - 50 << " more in events.log\n";
        break;
      }
      md << "- t = " << ev.t << " s: " << ev.text << "\n";
    }
  }
  return md.str();
}

void run_command(const VoArgs& args, aploop::cli::Context& ctx) {
  using namespace aploop;
  const int sources = !args.dataset.empty() + !args.images.empty() + !args.video.empty();
  require(sources == 1, "vo run: give exactly one of --dataset, --images, --video");
  require(args.imu == "on" || args.imu == "off",
          "vo run: --imu must be on or off, not '" + args.imu + "'");
  require(args.estimator == "ekf" || args.estimator == "window",
          "vo run: --estimator must be ekf or window, not '" + args.estimator + "'");
  require(args.max_features > 0, "vo run: --max-features must be positive");
  require(args.window >= 2, "vo run: --window must be at least 2");
  require(!args.mcap || APLOOP_CLI_FLEET,
          "vo run: --mcap: this aploop was built without the fleet module (ROS 2 recordings)");

  // Everything goes to a staged sibling folder moved into place at the end:
  // a failure leaves nothing, and --overwrite never touches the inputs (the
  // video file too), the current folder or a folder aploop did not write
  // (core/output.hpp). Checked before any source is opened, so a refused
  // output never grabs a camera.
  require(!args.out.empty(), "vo run: --out is required");
  aploop::StagedFolder staging(
      args.out, {{args.dataset, args.images, args.camera, args.video}, args.overwrite});

  std::unique_ptr<vo::FrameSource> frames;
  std::unique_ptr<camera::CameraModel> cam;
  Eigen::Isometry3d T_body_cam = Eigen::Isometry3d::Identity();
  std::vector<vo::ImuSample> imu;
  std::optional<fs::path> groundtruth;
  std::optional<vo::EurocDataset> dataset;
  if (!args.dataset.empty()) {
    vo::EurocOptions options;
    if (!args.camera.empty()) options.camera = args.camera;
    options.imu = args.imu == "on";
    dataset = vo::open_euroc(args.dataset, options);
    cam = dataset->camera->clone();
    T_body_cam = dataset->T_body_cam;
    imu = dataset->imu.samples;
    if (dataset->groundtruth_tum)
      groundtruth = *dataset->groundtruth_tum;
    else if (dataset->groundtruth_csv)
      groundtruth = *dataset->groundtruth_csv;
    frames =
        std::make_unique<vo::EurocFrameSource>(*dataset, cv::Size(cam->width(), cam->height()));
  } else {
    require(!args.camera.empty(), "vo run: --images and --video need --camera CALIB");
    cam = camera::load_camera(args.camera);
    if (!args.images.empty()) {
      vo::ImageFolderOptions options;
      if (args.rate > 0) options.rate_hz = args.rate;
      frames = std::make_unique<vo::ImageFolderSource>(args.images, options);
    } else {
      frames = std::make_unique<vo::VideoCaptureSource>(args.video);
    }
  }
  vo::RunOptions options;
  options.odometry.detector.max_features = args.max_features;
  options.odometry.window = args.window;
  options.odometry.denoise = args.denoise;
  options.use_imu = args.imu == "on";
  options.gyro_prior = args.gyro_prior;
  options.estimator = args.estimator == "window" ? vo::Estimator::window : vo::Estimator::ekf;
  const auto total = frames->total();
  Progress progress("vo", total.value_or(0), args.quiet || !total);
  options.progress = [&](std::size_t, std::optional<std::size_t>) { progress.advance(); };
  const auto result = vo::run_vo(*frames, *cam, T_body_cam, imu, options);
  progress.finish();

  const fs::path dir = staging.path();
  write_text_atomically(dir / "trajectory.tum", eval::format_tum(result.trajectory));
  if (result.fused) {
    write_text_atomically(dir / "vo_trajectory.tum", eval::format_tum(result.vo_trajectory));
  }
  vo::write_ply(dir / "points.ply", result.cloud);
  write_text_atomically(dir / "timing.json", timing_json(result.timer));
  std::string events;
  for (const auto& ev : result.events) events += std::to_string(ev.t) + " " + ev.text + "\n";
  write_text_atomically(dir / "events.log", events);

  std::optional<eval::EvalResult> evaluation;
  if (groundtruth && result.trajectory.size() >= 3) {
    eval::EvalOptions eo;
    eo.alignment = result.fused ? eval::Alignment::se3 : eval::Alignment::sim3;
    const auto gt = eval::read_trajectory(*groundtruth);
    auto e = eval::evaluate(gt, result.trajectory, eo);
    if (e.status == eval::EvalStatus::ok) {
      eval::write_report(e, dir);
      evaluation = std::move(e);
    }
  }
  write_text_atomically(dir / "report.md", report_markdown(args, result, evaluation));
#if APLOOP_CLI_FLEET
  if (args.mcap) {
    std::optional<eval::Trajectory> truth;
    if (groundtruth) truth = eval::read_trajectory(*groundtruth);
    write_recording(dir / "run.mcap", result, imu, truth);
  }
#endif
  staging.commit();

  std::cout << "EVO: " << result.frames << " frames, " << result.trajectory.size() << " poses, "
            << result.cloud.points.size() << " points, "
            << (result.fused ? "fused with the IMU" : "VO only") << ", " << result.counters.losses
            << " tracking losses\n";
  const auto t = result.timer.stats("total");
  std::cout << "time per frame: median " << t.median_ms << " ms (p90 " << t.p90_ms << " ms)\n";
  if (evaluation) {
    std::cout << "vs ground truth (" << eval::to_string(evaluation->alignment) << "): ATE RMSE "
              << evaluation->ate_rmse_m << " m, final displacement "
              << evaluation->final_displacement_m << " m over " << evaluation->path_length_m
              << " m = drift " << evaluation->drift_percent << " %\n";
  }
  std::cout << "wrote " << args.out << "/{trajectory.tum,points.ply,timing.json,report.md"
            << (evaluation ? ",summary.json,top_view.png,error_over_distance.png" : "")
            << (args.mcap ? ",run.mcap" : "") << "}\n";
  // Without an initialisation the trajectory holds at most the origin pose.
  if (result.counters.initialisations == 0) {
    std::cerr << "aploop vo run: tracking never initialised (no pose estimated)\n";
    ctx.exit_code = cli::kExitNegative;
  }
}

void setup_vo(CLI::App& app, aploop::cli::Context& ctx) {
  auto* vo = app.add_subcommand("vo", "EVO visual odometry with an omnidirectional camera");
  vo->require_subcommand(1);
  vo->footer(
      "Example:\n"
      "  aploop vo run --dataset out/indoor --out out/indoor-vo\n"
      "  aploop vo run --images frames/ --camera data/camera/cata480.yaml --rate 30 --out out/vo");
  auto args = std::make_shared<VoArgs>();
  auto* run = vo->add_subcommand("run", "Run EVO (VO + IMU EKF) over a sequence");
  run->footer(
      "Input: an EuRoC dataset folder (mav0/cam0, optional mav0/imu0, calibration from\n"
      "cam0/sensor.yaml), an image folder with stamps (data.csv, times.txt, numeric file\n"
      "names in ns, or --rate) or a live camera / video (--video 0, file or URL).\n"
      "Output folder: trajectory.tum, points.ply, timing.json, report.md, events.log and,\n"
      "with ground truth, summary.json, top_view.png, error_over_distance.png; with\n"
      "--mcap, run.mcap (a ROS 2 recording: aploop mcap info run.mcap).\n"
      "Example: aploop sim --scene indoor --preset short --out out/indoor &&\n"
      "         aploop vo run --dataset out/indoor --out out/indoor-vo\n"
      "         aploop vo run --dataset out/indoor --estimator window --out out/indoor-win");
  run->add_option("--dataset", args->dataset, "EuRoC dataset folder");
  run->add_option("--images", args->images, "Folder of images with timestamps");
  run->add_option("--video", args->video, "Camera index, video file or URL (OpenCV VideoCapture)");
  run->add_option("--rate", args->rate, "Frame rate for an image folder without stamps [Hz]");
  run->add_option("--camera", args->camera,
                  "Calibration file (OCamCalib .txt, omnidir or aploop .yaml); overrides the "
                  "dataset's");
  run->add_option("--imu", args->imu, "on: fuse the dataset's IMU in the EKF; off: VO only")
      ->capture_default_str();
  run->add_option("--estimator", args->estimator,
                  "ekf: the light EKF (Pi); window: keyframe window with the IMU between "
                  "keyframes, started by the visual-inertial initialisation")
      ->capture_default_str();
  run->add_option("--max-features", args->max_features, "Target number of tracked features")
      ->capture_default_str();
  run->add_option("--window", args->window, "Sliding window L [frames]")->capture_default_str();
  run->add_flag("--denoise", args->denoise, "EPF-denoise every frame first");
  run->add_flag("--gyro-prior", args->gyro_prior,
                "Predict each frame's rotation from the gyro (helps sudden rotations; off: see "
                "docs/vo.md)");
  run->add_option("--out", args->out, "Output folder")->required();
  run->add_flag("--overwrite", args->overwrite, "Replace an existing output folder");
  run->add_flag("--quiet", args->quiet, "No progress output");
  run->add_flag("--mcap", args->mcap,
                "Also write run.mcap: IMU, poses, /tf, ground truth and the cloud as a ROS 2 "
                "recording (Foxglove, ros2 bag)");
  run->callback([args, &ctx]() { run_command(*args, ctx); });
}

}  // namespace

APLOOP_COMMAND("vo", setup_vo);

}  // namespace aploop::cli::cmd_vo
