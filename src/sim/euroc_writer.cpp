#include "aploop/sim/euroc_writer.hpp"

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "aploop/camera/calibration_io.hpp"
#include "aploop/camera/equidistant.hpp"
#include "aploop/camera/hyperbolic.hpp"
#include "aploop/camera/pinhole.hpp"
#include "aploop/camera/unified.hpp"
#include "aploop/core/error.hpp"
#include "aploop/core/output.hpp"
#include "aploop/core/progress.hpp"
#include "aploop/core/stopwatch.hpp"
#include "aploop/core/text.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::sim {
namespace fs = std::filesystem;

std::string DatasetOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.check(camera_rate_hz > 0.0 && camera_rate_hz <= 1000.0, "camera_rate_hz", camera_rate_hz,
          "in (0, 1000]");
  v.check(imu_rate_hz > 0.0 && imu_rate_hz <= 10000.0, "imu_rate_hz", imu_rate_hz, "in (0, 10000]");
  if (duration) {
    v.check(*duration > 0.0 && *duration <= 3600.0, "duration", *duration, "in (0, 3600] s");
  }
  v.check(start_ns >= 0, "start_ns", start_ns, ">= 0");
  v.nested(render.validate(v.child("render")));
  v.nested(imu.validate(v.child("imu")));
  return v.message();
}

std::int64_t frame_stamp_ns(const DatasetOptions& o, std::size_t k) {
  return o.start_ns + std::llround(static_cast<double>(k) * 1e9 / o.camera_rate_hz);
}

namespace {

// Numbers as the shortest text that reads back as the same double, so the
// reader gets exactly the values the renderer used.
void emit_numbers(YAML::Emitter& y, const std::vector<double>& values) {
  y << YAML::Flow << YAML::BeginSeq;
  for (const double v : values) y << format_number(v);
  y << YAML::EndSeq;
}

// Kalibr's 4x4 matrix block: cols, rows, data (row-major).
void emit_matrix(YAML::Emitter& y, const char* key, const Eigen::Matrix4d& T) {
  y << YAML::Key << key << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "cols" << YAML::Value << 4 << YAML::Key << "rows" << YAML::Value << 4;
  y << YAML::Key << "data" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) y << format_number(T(r, c));
  }
  y << YAML::EndSeq << YAML::EndMap;
}

// A comment on its own line, after a blank line (as Kalibr's files have them).
void emit_section(YAML::Emitter& y, const char* comment) {
  y << YAML::Newline << YAML::Newline << YAML::Comment(comment);
}

std::string emitted(const YAML::Emitter& y) {
  APLOOP_CHECK(y.good(), y.GetLastError());
  return std::string(y.c_str()) + "\n";
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  require(out.good(), path.string() + ": cannot write");
}

// The camera as Kalibr names it (camera_model, intrinsics, distortion).
struct KalibrCamera {
  std::string model;
  std::vector<double> intrinsics;
  std::string distortion = "none";
  std::vector<double> coefficients = {0, 0, 0, 0};
  Eigen::Isometry3d T_body_cam;
};

// For the hyperbolic mirror the exactly equivalent unified ("omni", Kalibr's
// name) model with its own extrinsics, so Kalibr-style readers get a correct
// camera; aploop reads the native file.
KalibrCamera kalibr_camera(const camera::MountedCamera& cam) {
  KalibrCamera k;
  k.T_body_cam = cam.T_body_cam;
  if (const auto* h = dynamic_cast<const camera::HyperbolicCamera*>(cam.model.get())) {
    const auto u = h->to_unified();
    Eigen::Matrix3d R;
    R << 0, 1, 0, 1, 0, 0, 0, 0, -1;  // unified axes in hyperbolic axes
    k.T_body_cam.linear() = cam.T_body_cam.linear() * R;
    k.model = "omni";
    k.intrinsics = {u.xi, u.fx, u.fy, u.cx, u.cy};
    k.distortion = "radtan";
  } else if (const auto* un = dynamic_cast<const camera::UnifiedCamera*>(cam.model.get())) {
    const auto& p = un->params();
    k.model = "omni";
    k.intrinsics = {p.xi, p.fx, p.fy, p.cx, p.cy};
    k.distortion = "radtan";
    k.coefficients = {p.k1, p.k2, p.p1, p.p2};
  } else if (const auto* p = dynamic_cast<const camera::PinholeCamera*>(cam.model.get())) {
    k.model = "pinhole";
    k.intrinsics = {p->params().fx, p->params().fy, p->params().cx, p->params().cy};
    k.distortion = "radial-tangential";
  } else if (const auto* e = dynamic_cast<const camera::EquidistantCamera*>(cam.model.get())) {
    k.model = "pinhole";
    k.intrinsics = {e->params().fx, e->params().fy, e->params().cx, e->params().cy};
    k.distortion = "equidistant";
  } else {
    k.model = cam.model->type();  // polynomial (OCamCalib) or equirectangular: see the native file
  }
  return k;
}

// EuRoC cam0/sensor.yaml: Kalibr's keys, then aploop's exact model.
std::string camera_sensor_yaml(const camera::MountedCamera& cam, double rate,
                               const std::string& native) {
  const KalibrCamera k = kalibr_camera(cam);
  YAML::Emitter y;
  y << YAML::Comment("General sensor definitions.") << YAML::BeginMap;
  y << YAML::Key << "sensor_type" << YAML::Value << "camera";
  y << YAML::Key << "comment" << YAML::Value
    << "aploop synthetic " + cam.name + ": " + cam.description;
  emit_section(y, "Sensor extrinsics wrt. the body-frame.");
  emit_matrix(y, "T_BS", k.T_body_cam.matrix());
  emit_section(y, "Camera specific definitions.");
  y << YAML::Key << "rate_hz" << YAML::Value << format_number(rate);
  y << YAML::Key << "resolution" << YAML::Value << YAML::Flow << YAML::BeginSeq
    << cam.model->width() << cam.model->height() << YAML::EndSeq;
  y << YAML::Key << "camera_model" << YAML::Value << k.model;
  y << YAML::Key << "intrinsics" << YAML::Value;
  emit_numbers(y, k.intrinsics);
  y << YAML::Key << "distortion_model" << YAML::Value << k.distortion;
  y << YAML::Key << "distortion_coefficients" << YAML::Value;
  emit_numbers(y, k.coefficients);
  emit_section(y, "aploop: the exact model and its own extrinsics.");
  y << YAML::Key << "aploop_model" << YAML::Value << cam.model->type();
  y << YAML::Key << "aploop_calibration" << YAML::Value << native;
  emit_matrix(y, "aploop_T_BS", cam.T_body_cam.matrix());
  y << YAML::EndMap;
  return emitted(y);
}

std::string imu_sensor_yaml(const DatasetOptions& o) {
  YAML::Emitter y;
  y << YAML::Comment("General sensor definitions.") << YAML::BeginMap;
  y << YAML::Key << "sensor_type" << YAML::Value << "imu";
  y << YAML::Key << "comment" << YAML::Value << "aploop synthetic IMU (MPU-6050 class defaults)";
  emit_section(y, "Sensor extrinsics wrt. the body-frame.");
  emit_matrix(y, "T_BS", Eigen::Matrix4d::Identity());
  y << YAML::Key << "rate_hz" << YAML::Value << format_number(o.imu_rate_hz);
  emit_section(y, "inertial sensor noise model parameters (static)");
  const std::pair<const char*, std::pair<double, const char*>> noise[] = {
      {"gyroscope_noise_density", {o.imu.gyro_noise_density, "[ rad / s / sqrt(Hz) ]"}},
      {"gyroscope_random_walk", {o.imu.gyro_random_walk, "[ rad / s^2 / sqrt(Hz) ]"}},
      {"accelerometer_noise_density", {o.imu.accel_noise_density, "[ m / s^2 / sqrt(Hz) ]"}},
      {"accelerometer_random_walk", {o.imu.accel_random_walk, "[ m / s^3 / sqrt(Hz) ]"}}};
  for (const auto& [key, value] : noise) {
    y << YAML::Key << key << YAML::Value << format_number(value.first)
      << YAML::Comment(value.second);
  }
  y << YAML::EndMap;
  return emitted(y);
}

std::string ground_truth_sensor_yaml() {
  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Key << "sensor_type" << YAML::Value << "visual-inertial";
  y << YAML::Key << "comment" << YAML::Value << "exact ground truth of the body (IMU) frame";
  y << YAML::EndMap;
  return emitted(y);
}

std::string ns_string(std::int64_t ns) { return std::to_string(ns); }

}  // namespace

DatasetSummary write_euroc_dataset(const SceneSpec& spec, const camera::MountedCamera& cam,
                                   const DatasetOptions& options, const fs::path& out) {
  require_valid(options.validate());
  require(!out.empty(), "sim: output folder is empty");
  // Staged beside `out` and moved into place at the end (core/output.hpp):
  // nothing is left on failure and only an earlier aploop output is replaced.
  StagedFolder staged(out, {{}, options.overwrite});
  const fs::path& tmp = staged.path();
  const double duration =
      options.duration ? std::min(*options.duration, spec.design_duration) : spec.duration;
  const FlightTrajectory trajectory(spec.design, duration);
  DatasetSummary summary;
  {
    const fs::path mav = tmp / "mav0";
    for (const char* d : {"cam0/data", "imu0", "state_groundtruth_estimate0"})
      fs::create_directories(mav / d);
    if (options.render.depth) fs::create_directories(mav / "depth0" / "data");
    // Calibration.
    const std::string native = camera::save_camera(*cam.model, mav / "cam0");
    write_text(mav / "cam0" / "sensor.yaml",
               camera_sensor_yaml(cam, options.camera_rate_hz, native));
    write_text(mav / "imu0" / "sensor.yaml", imu_sensor_yaml(options));
    write_text(mav / "state_groundtruth_estimate0" / "sensor.yaml", ground_truth_sensor_yaml());
    // IMU and ground truth at the IMU rate.
    const auto imu =
        synthesize_imu(trajectory, options.imu_rate_hz, options.imu, options.seed * 3u + 11u);
    summary.imu_samples = imu.size();
    {
      std::ofstream f(mav / "imu0" / "data.csv");
      std::ofstream g(mav / "state_groundtruth_estimate0" / "data.csv");
      f << "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
           "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
      g << "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
           "q_RS_z [], "
           "v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
           "b_w_RS_S_y [rad s^-1], "
           "b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\n";
      char buf[512];
      for (std::size_t k = 0; k < imu.size(); ++k) {
        const auto& m = imu[k];
        const std::int64_t ns =
            options.start_ns + std::llround(static_cast<double>(k) * 1e9 / options.imu_rate_hz);
        std::snprintf(buf, sizeof buf, "%lld,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n",
                      static_cast<long long>(ns), m.gyro.x(), m.gyro.y(), m.gyro.z(), m.accel.x(),
                      m.accel.y(), m.accel.z());
        f << buf;
        const FlightState s = trajectory.state(m.t);
        const Eigen::Quaterniond q(s.T_world_body.linear());
        const Eigen::Vector3d p = s.T_world_body.translation();
        std::snprintf(buf, sizeof buf,
                      "%lld,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%."
                      "12g,%.12g,%.12g,%.12g,%.12g\n",
                      static_cast<long long>(ns), p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z(),
                      s.velocity_world.x(), s.velocity_world.y(), s.velocity_world.z(),
                      m.gyro_bias.x(), m.gyro_bias.y(), m.gyro_bias.z(), m.accel_bias.x(),
                      m.accel_bias.y(), m.accel_bias.z());
        g << buf;
      }
      require(f.good() && g.good(), tmp.string() + ": cannot write IMU or ground truth");
    }
    // Frames.
    RenderOptions ro = options.render;
    ro.seed = options.seed * 3u + 17u;
    std::optional<Renderer> renderer;  // the look-up table is only built when rendering
    if (options.images) renderer.emplace(spec.scene, cam, ro);
    const auto frames =
        static_cast<std::size_t>(std::floor(duration * options.camera_rate_hz + 1e-9)) + 1;
    std::ofstream cam_csv(mav / "cam0" / "data.csv"), depth_csv;
    cam_csv << "#timestamp [ns],filename\n";
    if (ro.depth) {
      depth_csv.open(mav / "depth0" / "data.csv");
      depth_csv << "#timestamp [ns],filename\n";
    }
    std::string tum =
        "# ground truth of the body frame at the camera stamps: t x y z qx qy qz qw\n";
    Progress progress("sim " + spec.name + " " + cam.name, frames, options.quiet);
    const Stopwatch stopwatch;
    for (std::size_t k = 0; k < frames; ++k) {
      const double t = static_cast<double>(k) / options.camera_rate_hz;
      const std::int64_t ns = frame_stamp_ns(options, k);
      const std::string name = ns_string(ns) + ".png";
      Frame frame;
      if (options.images) {
        frame = renderer->render(trajectory, t, k);
        require(cv::imwrite((mav / "cam0" / "data" / name).string(), frame.image),
                "sim: cannot write " + name);
        cam_csv << ns << "," << name << "\n";
      }
      if (options.images && ro.depth) {
        const std::string dname = ns_string(ns) + ".tiff";
        require(cv::imwrite((mav / "depth0" / "data" / dname).string(), frame.depth),
                "sim: cannot write " + dname);
        depth_csv << ns << "," << dname << "\n";
      }
      const FlightState s = trajectory.state(t);
      const Eigen::Quaterniond q(s.T_world_body.linear());
      const Eigen::Vector3d p = s.T_world_body.translation();
      char buf[256];
      std::snprintf(buf, sizeof buf, "%lld.%09lld %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n",
                    static_cast<long long>(ns / 1000000000),
                    static_cast<long long>(ns % 1000000000), p.x(), p.y(), p.z(), q.x(), q.y(),
                    q.z(), q.w());
      tum += buf;
      progress.advance();
    }
    progress.finish();
    summary.render_seconds = stopwatch.elapsed_seconds();
    require(cam_csv.good(), "sim: cannot write cam0/data.csv");
    cam_csv.close();
    write_text(tmp / "groundtruth.tum", tum);
    summary.frames = options.images ? frames : 0;
    summary.duration_s = duration;
    summary.path_length_m = trajectory.path_length();
    summary.frames_per_second =
        options.images && summary.render_seconds > 0 ? frames / summary.render_seconds : 0;
    nlohmann::json j;
    j["format"] = "aploop-sim-1";
    j["scene"] = spec.name;
    j["scene_description"] = spec.description;
    j["camera"] = cam.name;
    j["camera_description"] = cam.description;
    j["camera_model"] = cam.model->type();
    j["seed"] = options.seed;
    j["duration_s"] = duration;
    j["camera_rate_hz"] = options.camera_rate_hz;
    j["imu_rate_hz"] = options.imu_rate_hz;
    j["frames"] = frames;
    j["imu_samples"] = summary.imu_samples;
    j["path_length_m"] = summary.path_length_m;
    j["design_length_m"] = spec.design_length_m;
    j["design_duration_s"] = spec.design_duration;
    j["start_ns"] = options.start_ns;
    j["render"] = {{"supersampling", ro.supersampling},
                   {"exposure_time_s", ro.exposure_time},
                   {"exposure_amplitude", ro.exposure_amplitude},
                   {"gaussian_sigma", ro.gaussian_sigma},
                   {"salt_pepper", ro.salt_pepper},
                   {"depth", ro.depth}};
    j["imu"] = {{"gyro_noise_density", options.imu.gyro_noise_density},
                {"gyro_random_walk", options.imu.gyro_random_walk},
                {"accel_noise_density", options.imu.accel_noise_density},
                {"accel_random_walk", options.imu.accel_random_walk}};
    j["procedural_texture_fallback"] = spec.used_procedural_fallback;
    write_text(tmp / "sim.json", j.dump(2) + "\n");
  }
  staged.commit();
  return summary;
}

}  // namespace aploop::sim
