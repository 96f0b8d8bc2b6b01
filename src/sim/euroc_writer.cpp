#include "aploop/sim/euroc_writer.hpp"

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

namespace aploop::sim {
namespace fs = std::filesystem;

std::string DatasetOptions::validate() const {
  if (!(camera_rate_hz > 0.0 && camera_rate_hz <= 1000.0))
    return "camera_rate_hz must be in (0, 1000]";
  if (!(imu_rate_hz > 0.0 && imu_rate_hz <= 10000.0)) return "imu_rate_hz must be in (0, 10000]";
  if (duration && !(*duration > 0.0 && *duration <= 3600.0))
    return "duration must be in (0, 3600] s";
  if (start_ns < 0) return "start_ns must be >= 0";
  std::string p = render.validate();
  if (!p.empty()) return p;
  p = imu.validate();
  return p;
}

std::int64_t frame_stamp_ns(const DatasetOptions& o, std::size_t k) {
  return o.start_ns + std::llround(static_cast<double>(k) * 1e9 / o.camera_rate_hz);
}

namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string matrix_yaml(const Eigen::Matrix4d& T) {
  std::string s = "T_BS:\n  cols: 4\n  rows: 4\n  data: [";
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      s += num(T(r, c));
      if (r * 4 + c < 15)
        s += r * 4 + c == 3 || r * 4 + c == 7 || r * 4 + c == 11 ? ",\n         " : ", ";
    }
  }
  return s + "]\n";
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  require(out.good(), path.string() + ": cannot write");
}

// EuRoC cam0/sensor.yaml. For the hyperbolic mirror the exactly equivalent
// unified ("omni", Kalibr's name) model is written with its own extrinsics,
// so Kalibr-style readers get a correct camera; aploop reads the native file.
std::string camera_sensor_yaml(const camera::MountedCamera& cam, double rate,
                               const std::string& native) {
  std::string model, intrinsics, distortion = "none", coeffs = "[0, 0, 0, 0]";
  Eigen::Isometry3d T = cam.T_body_cam;
  if (const auto* h = dynamic_cast<const camera::HyperbolicCamera*>(cam.model.get())) {
    const auto u = h->to_unified();
    Eigen::Matrix3d R;
    R << 0, 1, 0, 1, 0, 0, 0, 0, -1;  // unified axes in hyperbolic axes
    T.linear() = cam.T_body_cam.linear() * R;
    model = "omni";
    intrinsics = "[" + num(u.xi) + ", " + num(u.fx) + ", " + num(u.fy) + ", " + num(u.cx) + ", " +
                 num(u.cy) + "]";
    distortion = "radtan";
  } else if (const auto* u = dynamic_cast<const camera::UnifiedCamera*>(cam.model.get())) {
    const auto& p = u->params();
    model = "omni";
    intrinsics = "[" + num(p.xi) + ", " + num(p.fx) + ", " + num(p.fy) + ", " + num(p.cx) + ", " +
                 num(p.cy) + "]";
    distortion = "radtan";
    coeffs = "[" + num(p.k1) + ", " + num(p.k2) + ", " + num(p.p1) + ", " + num(p.p2) + "]";
  } else if (const auto* p = dynamic_cast<const camera::PinholeCamera*>(cam.model.get())) {
    model = "pinhole";
    intrinsics = "[" + num(p->params().fx) + ", " + num(p->params().fy) + ", " +
                 num(p->params().cx) + ", " + num(p->params().cy) + "]";
    distortion = "radial-tangential";
  } else if (const auto* e = dynamic_cast<const camera::EquidistantCamera*>(cam.model.get())) {
    model = "pinhole";
    intrinsics = "[" + num(e->params().fx) + ", " + num(e->params().fy) + ", " +
                 num(e->params().cx) + ", " + num(e->params().cy) + "]";
    distortion = "equidistant";
  } else {
    model = cam.model->type();  // polynomial (OCamCalib) or equirectangular: see the native file
    intrinsics = "[]";
  }
  std::string s =
      "# General sensor definitions.\nsensor_type: camera\ncomment: aploop synthetic " + cam.name +
      ": " + cam.description + "\n\n# Sensor extrinsics wrt. the body-frame.\n" +
      matrix_yaml(T.matrix()) + "\n# Camera specific definitions.\nrate_hz: " + num(rate) +
      "\nresolution: [" + std::to_string(cam.model->width()) + ", " +
      std::to_string(cam.model->height()) + "]\ncamera_model: " + model +
      "\nintrinsics: " + intrinsics + "\ndistortion_model: " + distortion +
      "\ndistortion_coefficients: " + coeffs +
      "\n\n# aploop: the exact model and its own extrinsics.\naploop_model: " + cam.model->type() +
      "\naploop_calibration: " + native + "\naploop_" + matrix_yaml(cam.T_body_cam.matrix());
  return s;
}

std::string imu_sensor_yaml(const DatasetOptions& o) {
  return "# General sensor definitions.\nsensor_type: imu\ncomment: aploop synthetic IMU (MPU-6050 "
         "class "
         "defaults)\n\n# Sensor extrinsics wrt. the body-frame.\n" +
         matrix_yaml(Eigen::Matrix4d::Identity()) + "rate_hz: " + num(o.imu_rate_hz) +
         "\n\n# inertial sensor noise model parameters (static)\ngyroscope_noise_density: " +
         num(o.imu.gyro_noise_density) +
         "     # [ rad / s / sqrt(Hz) ]\ngyroscope_random_walk: " + num(o.imu.gyro_random_walk) +
         "     # [ rad / s^2 / sqrt(Hz) ]\naccelerometer_noise_density: " +
         num(o.imu.accel_noise_density) +
         "   # [ m / s^2 / sqrt(Hz) ]\naccelerometer_random_walk: " + num(o.imu.accel_random_walk) +
         "     # [ m / s^3 / sqrt(Hz) ]\n";
}

std::string ns_string(std::int64_t ns) { return std::to_string(ns); }

}  // namespace

DatasetSummary write_euroc_dataset(const SceneSpec& spec, const camera::MountedCamera& cam,
                                   const DatasetOptions& options, const fs::path& out) {
  const std::string problem = options.validate();
  require(problem.empty(), "sim: " + problem);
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
    write_text(
        mav / "state_groundtruth_estimate0" / "sensor.yaml",
        "sensor_type: visual-inertial\ncomment: exact ground truth of the body (IMU) frame\n");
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
