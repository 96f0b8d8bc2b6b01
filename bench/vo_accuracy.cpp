// EVO accuracy over rendered sequences (issue 4), VO-only and fused, beside
// the thesis's numbers: ATE RMSE (Sim(3) for VO-only, SE(3) for fused), x-y
// RMSE (the thesis's metric for the tracked flights), final displacement,
// drift (final displacement / path length), mean RPE, tracking losses. Each
// dataset is an `aploop sim` folder; several seeds of a scene are grouped and
// reported as mean and spread (min..max).
//
//   build/bench/vo_accuracy --out DIR DATASET... [--camera CALIB] [--modes vo,fused]
//                           [--estimators ekf,window]
//
// Fused runs are repeated per estimator (issue 14): the EKF and the keyframe
// window; the window's solve time per keyframe (median, p90, max) and its
// initialisation time are in the per-run table.
//
// Writes DIR/results.md (tables), DIR/results.json and DIR/<dataset>_<mode>.png
// (top views); prints the tables.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <sstream>

#include "aploop/camera/hyperbolic.hpp"
#include "aploop/camera/model_fit.hpp"
#include "aploop/core/error.hpp"
#include "aploop/core/file_io.hpp"
#include "aploop/core/output.hpp"
#include "aploop/core/stats.hpp"
#include "aploop/eval/metrics.hpp"
#include "aploop/eval/report.hpp"
#include "aploop/vo/dataset.hpp"
#include "aploop/vo/frame_source.hpp"
#include "aploop/vo/run.hpp"

namespace fs = std::filesystem;

namespace {

struct Thesis {
  std::string text;  ///< The thesis's figures for this scene, as printed.
};

// results.md, EVO section (flight mode for the tracked trajectories).
const std::map<std::string, Thesis> kThesis = {
    {"urban-canyon", {"RMSE 10.66 m, displacement 27.12 m, drift 6.8 % (SVO 19.13 / 60.61 m)"}},
    {"indoor", {"RMSE 0.91 m, displacement 0.14 m, drift 0.5 % (SVO 0.14 / 0.004 m)"}},
    {"office", {"displacement 0.10 m (0.5 %), x-y 0.04 m"}},
    {"line", {"x-y RMSE 0.07 m (manual 0.03)"}},
    {"liftoff", {"x-y RMSE 0.06 m (manual 0.06)"}},
    {"square-heading", {"x-y RMSE 0.08 m (manual 0.07)"}},
    {"square-fixed", {"x-y RMSE 0.09 m (manual 0.05)"}},
    {"circle-heading", {"x-y RMSE 0.11 m (manual 0.06)"}},
    {"circle-fixed", {"x-y RMSE 0.10 m (manual 0.04)"}},
};

struct Row {
  std::string dataset, scene, camera, mode;  ///< mode: vo, fused-ekf, fused-window
  unsigned seed = 0;
  bool ok = false;
  double ate = 0, xy = 0, displacement = 0, drift = 0, rpe_percent = 0, path = 0, scale = 1;
  double end_scale = 0;  ///< estimated / true path length over the last 3 s
  std::size_t losses = 0, poses = 0, frames = 0;
  double median_ms = 0;
  double solve_median_ms = 0, solve_p90_ms = 0, solve_max_ms = 0, init_t = -1, init_scale = 0;
  /// CPU time of the window update per keyframe (the thread's clock, so a
  /// loaded machine does not inflate it): median and p95 of the total, and
  /// the medians of its parts (WindowSolveProfile).
  double cpu_median_ms = 0, cpu_p95_ms = 0;
  aploop::vo::WindowSolveProfile cpu_part_median;
  double residuals_median = 0;
  std::size_t keyframes = 0;
};

// Median and p95 of the window's per-keyframe CPU time, medians of its parts.
void window_cpu(const std::vector<aploop::vo::WindowKeyframeLog>& log, Row& row) {
  std::vector<double> total, build, ceres, outliers, marg, linear, resid, jac, residuals;
  for (const auto& l : log) {
    if (l.cpu.total_ms() <= 0) continue;  // keyframes added without a solve
    total.push_back(l.cpu.total_ms());
    build.push_back(l.cpu.build_ms);
    ceres.push_back(l.cpu.ceres_ms);
    outliers.push_back(l.cpu.outliers_ms);
    marg.push_back(l.cpu.marginalise_ms);
    linear.push_back(l.cpu.linear_solver_ms);
    resid.push_back(l.cpu.residual_eval_ms);
    jac.push_back(l.cpu.jacobian_eval_ms);
    residuals.push_back(l.residuals);
  }
  if (total.empty()) return;
  row.cpu_median_ms = aploop::median(total);
  row.cpu_p95_ms = aploop::percentile(total, 95);
  row.cpu_part_median = {aploop::median(build), aploop::median(ceres),  aploop::median(outliers),
                         aploop::median(marg),  aploop::median(linear), aploop::median(resid),
                         aploop::median(jac)};
  row.residuals_median = aploop::median(residuals);
}

double xy_rmse(const aploop::eval::EvalResult& e) {
  double ss = 0;
  for (std::size_t i = 0; i < e.gt_positions.size(); ++i) {
    ss += (e.gt_positions[i] - e.est_positions[i]).head<2>().squaredNorm();
  }
  return e.gt_positions.empty() ? 0 : std::sqrt(ss / static_cast<double>(e.gt_positions.size()));
}

// The estimate's metric scale at the end of the run: its path length over
// the true one across the last `seconds` of matched poses (1 when right).
double end_scale_ratio(const aploop::eval::EvalResult& e, double seconds) {
  double est = 0, gt = 0;
  for (std::size_t i = 1; i < e.stamps.size(); ++i) {
    if (e.stamps[i] < e.stamps.back() - seconds) continue;
    est += (e.est_positions[i] - e.est_positions[i - 1]).norm();
    gt += (e.gt_positions[i] - e.gt_positions[i - 1]).norm();
  }
  return gt > 0 ? est / gt : 0;
}

// Ground truth at t (linear in position, slerp in rotation; clamped at the ends).
Eigen::Isometry3d gt_at(const aploop::eval::Trajectory& gt, double t) {
  const auto it = std::lower_bound(gt.stamps.begin(), gt.stamps.end(), t);
  if (it == gt.stamps.begin()) return gt.poses.front();
  if (it == gt.stamps.end()) return gt.poses.back();
  const auto i = static_cast<std::size_t>(it - gt.stamps.begin());
  const double a = (t - gt.stamps[i - 1]) / (gt.stamps[i] - gt.stamps[i - 1]);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = (1 - a) * gt.poses[i - 1].translation() + a * gt.poses[i].translation();
  T.linear() = Eigen::Quaterniond(gt.poses[i - 1].linear())
                   .slerp(a, Eigen::Quaterniond(gt.poses[i].linear()))
                   .toRotationMatrix();
  return T;
}

double yaw_deg(const Eigen::Matrix3d& R) {
  return std::atan2(R(1, 0), R(0, 0)) * 180.0 / 3.14159265358979323846;
}

double wrap_deg(double a) {
  while (a > 180) a -= 360;
  while (a < -180) a += 360;
  return a;
}

// Per keyframe of the window (issue 14's diagnosis), against the ground
// truth, in the frame the drift is measured in (the estimate aligned at its
// first pose): position error along and across the true direction of
// travel, heading and tilt errors, speed ratio, the window's scale over its
// last 8 keyframes against the true path, the estimate's change between its
// first solve and its marginalisation, and the solve's figures.
std::string window_log_csv(const std::vector<aploop::vo::WindowKeyframeLog>& log,
                           const aploop::eval::Trajectory& gt,
                           const aploop::eval::Trajectory& est) {
  std::ostringstream o;
  o << "t,err_along_m,err_cross_m,err_up_m,heading_err_deg,tilt_err_deg,speed_ratio,"
       "window_scale,bg_x,bg_y,bg_z,ba_x,ba_y,ba_z,marg_shift_along_m,marg_heading_change_deg,"
       "tracked,"
       "with_depth,features,residuals,iterations,converged,dropped,cost0,cost1,prior_rank,vo_"
       "scale,cpu_build_ms,cpu_ceres_ms,cpu_outliers_ms,cpu_marginalise_ms,linear_solver_ms,"
       "residual_eval_ms,jacobian_eval_ms\n";
  if (log.empty() || est.empty()) return o.str();
  const double t0 = est.stamps.front();
  const Eigen::Isometry3d align = gt_at(gt, t0) * est.poses.front().inverse();
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  for (std::size_t k = 0; k < log.size(); ++k) {
    const auto& l = log[k];
    const Eigen::Isometry3d G = gt_at(gt, l.t);
    const Eigen::Vector3d p = align * l.p;
    const Eigen::Matrix3d R = align.linear() * l.R;
    const Eigen::Vector3d v = align.linear() * l.v;
    const Eigen::Vector3d vg =
        (gt_at(gt, l.t + 0.02).translation() - gt_at(gt, l.t - 0.02).translation()) / 0.04;
    Eigen::Vector3d along = Eigen::Vector3d(vg.x(), vg.y(), 0);
    along = along.norm() > 1e-6 ? along.normalized() : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d cross = Eigen::Vector3d::UnitZ().cross(along);
    const Eigen::Vector3d e = p - G.translation();
    const double tilt = std::acos(std::clamp((R.col(2)).dot(G.linear().col(2)), -1.0, 1.0));
    double est_path = 0, gt_path = 0;
    const std::size_t from = k >= 7 ? k - 7 : 0;
    for (std::size_t j = from + 1; j <= k; ++j) {
      est_path += (log[j].p - log[j - 1].p).norm();
      gt_path += (gt_at(gt, log[j].t).translation() - gt_at(gt, log[j - 1].t).translation()).norm();
    }
    // Signed: the last estimate's error along the travel minus the first one's.
    const double shift = l.marginalised ? (align.linear() * (l.p_last - l.p)).dot(along) : 0;
    const double dyaw = l.marginalised ? wrap_deg(yaw_deg(l.R_last) - yaw_deg(l.R)) : 0;
    char line[800];
    std::snprintf(
        line, sizeof line,
        "%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,"
        "%.4f,%d,%d,%d,%d,%d,%d,%d,%.1f,%.1f,%d,%.4f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f\n",
        l.t - t0, e.dot(along), e.dot(cross), e.z(), wrap_deg(yaw_deg(R) - yaw_deg(G.linear())),
        tilt * kDeg, vg.norm() > 1e-3 ? v.norm() / vg.norm() : 0,
        gt_path > 1e-6 ? est_path / gt_path : 0, l.bg.x(), l.bg.y(), l.bg.z(), l.ba.x(), l.ba.y(),
        l.ba.z(), shift, dyaw, l.tracked, l.with_depth, l.features, l.residuals, l.iterations,
        l.converged ? 1 : 0, l.dropped, l.initial_cost, l.final_cost, l.prior_rank, l.scale,
        l.cpu.build_ms, l.cpu.ceres_ms, l.cpu.outliers_ms, l.cpu.marginalise_ms,
        l.cpu.linear_solver_ms, l.cpu.residual_eval_ms, l.cpu.jacobian_eval_ms);
    o << line;
  }
  return o.str();
}

std::string stat(const std::vector<double>& v, int digits) {
  if (v.empty()) return "-";
  double mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << mean;
  if (v.size() > 1) s << " (" << *lo << ".." << *hi << ")";
  return s.str();
}

}  // namespace

int main(int argc, char** argv) try {
  std::vector<fs::path> datasets;
  fs::path out;
  std::string camera_override;
  bool assume_hyperbolic = false;
  std::optional<double> scale_walk;
  bool gyro_prior = aploop::vo::RunOptions{}.gyro_prior;
  bool rotation_warp = aploop::vo::TrackerOptions{}.rotation_warp;
  std::vector<std::string> modes = {"vo", "fused"};
  std::vector<std::string> estimators = {"ekf", "window"};
  aploop::vo::WindowOptions window;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help") {
      std::cout << "usage: vo_accuracy --out DIR DATASET... [--camera CALIB] [--modes vo,fused]\n"
                   "       [--estimators ekf,window] (fused runs per estimator)\n"
                   "       [--window-size N] [--bearing-sigma RAD] [--min-parallax DEG] "
                   "[--init-seconds S]\n"
                   "       [--init-max-scale-sigma F]  (the window's initialisation: largest\n"
                   "                                    scale change under an accelerometer bias;\n"
                   "                                    0 = off, the default)\n"
                   "       [--init-attempts N]  (consecutive initialisation attempts that must\n"
                   "                             agree; 2 = the rule before issue 14's fix)\n"
                   "       [--fej | --no-fej]  (first-estimate Jacobians for the prior's states;\n"
                   "                           off by default)\n"
                   "       [--handover | --no-handover]  (move the anchor of a tracked feature\n"
                   "                                      whose anchor is marginalised; off)\n"
                   "       [--reanchor | --no-reanchor]  (VINS-Mono's depth shift at a\n"
                   "                                      marginalisation; on by default)\n"
                   "       [--no-prior]  (no marginalisation prior: the oldest keyframe fixed)\n"
                   "       [--iterations N]  (Levenberg-Marquardt iterations per window solve)\n"
                   "       [--trust-region R]  (its first trust region radius)\n"
                   "       [--accel-walk S]  (the window's accelerometer bias random walk)\n"
                   "       [--accel-bias-sigma S]  (the window's prior on the first keyframe's\n"
                   "                                accelerometer bias [m/s^2])\n"
                   "       [--gyro-prior | --no-gyro-prior] [--no-rotation-warp] [--scale-walk S]\n"
                   "       [--assume-hyperbolic]  (run EVO with the best hyperbolic fit of the\n"
                   "                               dataset's camera: the thesis's mismatch)\n"
                   "example: build/bench/vo_accuracy --out out/vo-bench out/indoor-1 out/line-1\n";
      return 0;
    }
    if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--scale-walk" && i + 1 < argc) {
      scale_walk = std::stod(argv[++i]);
    } else if (a == "--no-gyro-prior") {
      gyro_prior = false;
    } else if (a == "--gyro-prior") {
      gyro_prior = true;
    } else if (a == "--no-rotation-warp") {
      rotation_warp = false;  // translation-only LK, as before issue 14
    } else if (a == "--assume-hyperbolic") {
      assume_hyperbolic = true;
    } else if (a == "--camera" && i + 1 < argc) {
      camera_override = argv[++i];
    } else if (a == "--window-size" && i + 1 < argc) {
      window.size = std::stoi(argv[++i]);
    } else if (a == "--bearing-sigma" && i + 1 < argc) {
      window.bearing_sigma_rad = std::stod(argv[++i]);
    } else if (a == "--accel-bias-sigma" && i + 1 < argc) {
      window.accel_bias_sigma = std::stod(argv[++i]);
    } else if (a == "--accel-walk" && i + 1 < argc) {
      window.noise.accel_random_walk = std::stod(argv[++i]);
    } else if (a == "--iterations" && i + 1 < argc) {
      window.iterations = std::stoi(argv[++i]);
    } else if (a == "--trust-region" && i + 1 < argc) {
      window.initial_trust_region = std::stod(argv[++i]);
    } else if (a == "--no-prior") {
      window.marginalisation_prior = false;
    } else if (a == "--reanchor") {
      window.reanchor_on_used_observations = true;
    } else if (a == "--no-reanchor") {
      window.reanchor_on_used_observations = false;
    } else if (a == "--init-max-scale-sigma" && i + 1 < argc) {
      window.init_max_scale_sigma = std::stod(argv[++i]);
    } else if (a == "--fej") {
      window.first_estimate_jacobians = true;
    } else if (a == "--handover") {
      window.hand_over_anchors = true;
    } else if (a == "--no-handover") {
      window.hand_over_anchors = false;
    } else if (a == "--no-fej") {
      window.first_estimate_jacobians = false;
    } else if (a == "--init-attempts" && i + 1 < argc) {
      window.init_agreement_attempts = std::stoi(argv[++i]);
    } else if (a == "--init-seconds" && i + 1 < argc) {
      window.init_min_s = std::stod(argv[++i]);
    } else if (a == "--min-parallax" && i + 1 < argc) {
      window.min_parallax_deg = std::stod(argv[++i]);
    } else if (a == "--estimators" && i + 1 < argc) {
      estimators.clear();
      std::stringstream ss(argv[++i]);
      for (std::string m; std::getline(ss, m, ',');) {
        aploop::require(m == "ekf" || m == "window",
                        "vo_accuracy: --estimators: '" + m + "' is not ekf or window");
        estimators.push_back(m);
      }
    } else if (a == "--modes" && i + 1 < argc) {
      modes.clear();
      std::stringstream ss(argv[++i]);
      for (std::string m; std::getline(ss, m, ',');) modes.push_back(m);
    } else {
      datasets.emplace_back(a);
    }
  }
  aploop::require(!out.empty() && !datasets.empty(), "vo_accuracy: need --out DIR and datasets");
  fs::create_directories(out);
  cv::setNumThreads(1);

  std::vector<Row> rows;
  for (const auto& dir : datasets) {
    const auto sim = nlohmann::json::parse(aploop::read_text_file(dir / "sim.json"));
    aploop::vo::EurocOptions eo;
    if (!camera_override.empty()) eo.camera = camera_override;
    auto dataset = aploop::vo::open_euroc(dir, eo);
    std::string camera_note;
    if (assume_hyperbolic) {
      // The thesis's mismatch: EVO assumes a hyperbolic mirror; use the best
      // hyperbolic fit of the dataset's true camera.
      const auto fit = aploop::camera::fit_hyperbolic(*dataset.camera);
      char note[96];
      std::snprintf(note, sizeof note, " as hyperbolic (fit %.1f px RMS)", fit.rms_px);
      camera_note = note;
      dataset.camera = std::make_unique<aploop::camera::HyperbolicCamera>(fit.params);
    }
    const auto gt = aploop::eval::read_trajectory(*dataset.groundtruth_tum);
    std::vector<std::string> runs;
    for (const auto& mode : modes) {
      if (mode != "fused") {
        runs.push_back(mode);
        continue;
      }
      for (const auto& e : estimators) runs.push_back("fused-" + e);
    }
    for (const auto& mode : runs) {
      Row row;
      row.dataset = dir.filename().string();
      row.scene = sim.at("scene").get<std::string>();
      row.camera = sim.at("camera").get<std::string>() + camera_note +
                   (camera_override.empty() ? "" : " as " + dataset.camera->type());
      row.seed = sim.at("seed").get<unsigned>();
      row.mode = mode;
      aploop::vo::EurocFrameSource frames(dataset);
      aploop::vo::RunOptions options;
      const bool fused = mode != "vo";
      options.use_imu = fused;
      options.window = window;
      options.estimator =
          mode == "fused-window" ? aploop::vo::Estimator::window : aploop::vo::Estimator::ekf;
      if (scale_walk) options.ekf.log_scale_random_walk = *scale_walk;
      options.gyro_prior = gyro_prior;
      options.odometry.tracker.rotation_warp = rotation_warp;
      std::fprintf(stderr, "vo_accuracy: %s %s ...\n", row.dataset.c_str(), mode.c_str());
      const auto r = aploop::vo::run_vo(frames, *dataset.camera, dataset.T_body_cam,
                                        dataset.imu.samples, options);
      row.losses = r.counters.losses;
      row.poses = r.trajectory.size();
      row.frames = r.frames;
      row.median_ms = r.timer.stats("total").median_ms;
      row.scale = r.final_scale;
      if (r.timer.stats("window_solve").count > 0) {
        const auto solve = r.timer.stats("window_solve");
        row.solve_median_ms = solve.median_ms;
        row.solve_p90_ms = solve.p90_ms;
        for (double ms : r.timer.samples("window_solve"))
          row.solve_max_ms = std::max(row.solve_max_ms, ms);
      }
      window_cpu(r.window_counters.log, row);
      // Relative to the first frame (EuRoC stamps are absolute).
      row.init_t = r.window_counters.init_t < 0 || r.trajectory.stamps.empty()
                       ? -1
                       : r.window_counters.init_t - r.vo_trajectory.stamps.front();
      row.init_scale = r.window_counters.init_scale;
      row.keyframes = r.window_counters.keyframes;
      aploop::eval::EvalOptions ev;
      ev.alignment = fused ? aploop::eval::Alignment::se3 : aploop::eval::Alignment::sim3;
      if (r.trajectory.size() >= 3) {
        const auto e = aploop::eval::evaluate(gt, r.trajectory, ev);
        if (e.status == aploop::eval::EvalStatus::ok) {
          row.ok = true;
          row.ate = e.ate_rmse_m;
          row.xy = xy_rmse(e);
          row.displacement = e.final_displacement_m;
          row.drift = e.drift_percent;
          row.path = e.path_length_m;
          row.end_scale = end_scale_ratio(e, 3.0);
          double rpe = 0;
          for (const auto& seg : e.rpe) rpe += seg.trans_mean_percent;
          row.rpe_percent = e.rpe.empty() ? 0 : rpe / static_cast<double>(e.rpe.size());
          cv::imwrite((out / (row.dataset + "_" + mode + ".png")).string(),
                      aploop::eval::plot_top_view(e));
          if (!r.window_counters.log.empty()) {
            aploop::write_text_atomically(out / (row.dataset + "_" + mode + "_keyframes.csv"),
                                          window_log_csv(r.window_counters.log, gt, r.trajectory));
          }
        }
      }
      rows.push_back(row);
    }
  }

  // Per-run table, then per scene and mode over the seeds.
  std::ostringstream md;
  md << "| dataset | camera | mode | poses/frames | losses | ATE RMSE [m] | x-y RMSE [m] | final "
        "displ. [m] | path [m] | drift [%] | RPE [%] | median ms | keyframes | init [s] | solve "
        "median / p90 / max [ms] | end scale "
        "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  nlohmann::ordered_json js = nlohmann::ordered_json::array();
  for (const auto& r : rows) {
    char line[512];
    std::snprintf(line, sizeof line,
                  "| %s | %s | %s | %zu/%zu | %zu | %.3f | %.3f | %.3f | %.2f | %.2f | %.2f | "
                  "%.1f | %zu | %.2f | %.1f / %.1f / %.1f | %.3f |\n",
                  r.dataset.c_str(), r.camera.c_str(), r.mode.c_str(), r.poses, r.frames, r.losses,
                  r.ate, r.xy, r.displacement, r.path, r.drift, r.rpe_percent, r.median_ms,
                  r.keyframes, r.init_t, r.solve_median_ms, r.solve_p90_ms, r.solve_max_ms,
                  r.end_scale);
    md << (r.ok ? std::string(line)
                : "| " + r.dataset + " | " + r.camera + " | " + r.mode +
                      " | FAILED (no evaluation) |\n");
    js.push_back({{"dataset", r.dataset},
                  {"scene", r.scene},
                  {"camera", r.camera},
                  {"seed", r.seed},
                  {"mode", r.mode},
                  {"ok", r.ok},
                  {"ate_rmse_m", r.ate},
                  {"xy_rmse_m", r.xy},
                  {"final_displacement_m", r.displacement},
                  {"path_m", r.path},
                  {"drift_percent", r.drift},
                  {"rpe_percent", r.rpe_percent},
                  {"losses", r.losses},
                  {"poses", r.poses},
                  {"frames", r.frames},
                  {"median_total_ms", r.median_ms},
                  {"final_scale", r.scale},
                  {"end_scale_ratio", r.end_scale},
                  {"keyframes", r.keyframes},
                  {"window_init_t", r.init_t},
                  {"window_init_scale", r.init_scale},
                  {"window_solve_median_ms", r.solve_median_ms},
                  {"window_solve_p90_ms", r.solve_p90_ms},
                  {"window_solve_max_ms", r.solve_max_ms},
                  {"window_cpu_median_ms", r.cpu_median_ms},
                  {"window_cpu_p95_ms", r.cpu_p95_ms},
                  {"window_cpu_part_median_ms",
                   {{"build", r.cpu_part_median.build_ms},
                    {"ceres", r.cpu_part_median.ceres_ms},
                    {"outliers", r.cpu_part_median.outliers_ms},
                    {"marginalise", r.cpu_part_median.marginalise_ms},
                    {"ceres_linear_solver_wall", r.cpu_part_median.linear_solver_ms},
                    {"ceres_residual_eval_wall", r.cpu_part_median.residual_eval_ms},
                    {"ceres_jacobian_eval_wall", r.cpu_part_median.jacobian_eval_ms}}},
                  {"window_residuals_median", r.residuals_median}});
  }
  md << "\n| scene | camera | mode | seeds | ATE RMSE [m] | x-y RMSE [m] | drift [%] | losses | "
        "thesis |\n|---|---|---|---|---|---|---|---|---|\n";
  std::map<std::string, std::vector<const Row*>> groups;
  for (const auto& r : rows) groups[r.scene + "|" + r.camera + "|" + r.mode].push_back(&r);
  for (const auto& [key, g] : groups) {
    std::vector<double> ate, xy, drift;
    std::size_t losses = 0, failed = 0;
    for (const Row* r : g) {
      losses += r->losses;
      if (!r->ok) {
        ++failed;
        continue;
      }
      ate.push_back(r->ate);
      xy.push_back(r->xy);
      drift.push_back(r->drift);
    }
    const auto t = kThesis.find(g.front()->scene);
    md << "| " << g.front()->scene << " | " << g.front()->camera << " | " << g.front()->mode
       << " | " << g.size() << (failed ? " (" + std::to_string(failed) + " failed)" : "") << " | "
       << stat(ate, 3) << " | " << stat(xy, 3) << " | " << stat(drift, 2) << " | " << losses
       << " | " << (t != kThesis.end() ? t->second.text : "") << " |\n";
  }
  // The window's CPU time per keyframe and where it goes (medians).
  bool any_window = false;
  for (const auto& r : rows) any_window |= r.cpu_median_ms > 0;
  if (any_window) {
    md << "\n| dataset | mode | window CPU per keyframe median / p95 [ms] | build | ceres | "
          "outliers | marginalise | residuals |\n|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : rows) {
      if (r.cpu_median_ms <= 0) continue;
      const auto& c = r.cpu_part_median;
      char line[320];
      std::snprintf(line, sizeof line,
                    "| %s | %s | %.1f / %.1f | %.1f | %.1f | %.1f | %.1f | %.0f |\n",
                    r.dataset.c_str(), r.mode.c_str(), r.cpu_median_ms, r.cpu_p95_ms, c.build_ms,
                    c.ceres_ms, c.outliers_ms, c.marginalise_ms, r.residuals_median);
      md << line;
    }
  }
  aploop::write_text_atomically(out / "results.md", md.str());
  aploop::write_text_atomically(out / "results.json", js.dump(2) + "\n");
  std::cout << md.str();
  return 0;
} catch (const std::exception& e) {
  std::cerr << "vo_accuracy: error: " << e.what() << "\n";
  return 2;
}
