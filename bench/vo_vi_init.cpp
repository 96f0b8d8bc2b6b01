// Visual-inertial initialisation (issue 14) on EVO's own VO-only output:
// keyframes every 0.2 s over the first T seconds of the VO trajectory (up
// to scale), the dataset's IMU, then initialise_visual_inertial (linear) and
// refine_visual_inertial; scale and gravity against the ground truth.
//
//   build/bench/vo_vi_init DATASET... [--seconds 2,3,5] [--rotation-warp on|off]
//                          [--accel-bias-sigma S]  (the refinement's prior)
//                          [--vo-position-sigma M] (VO position noise in the refinement)
//
// The true scale is the least-squares s of s R (p_vo - p_vo0) = p_gt - p_gt0
// with R aligning the first keyframe's body attitudes; the true gravity in
// the VO world is R^T (0, 0, -9.81).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "aploop/core/error.hpp"
#include "aploop/eval/trajectory.hpp"
#include "aploop/vo/dataset.hpp"
#include "aploop/vo/frame_source.hpp"
#include "aploop/vo/run.hpp"
#include "aploop/vo/vi_initialisation.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

// The ground-truth pose nearest in time.
Eigen::Isometry3d nearest(const aploop::eval::Trajectory& t, double stamp) {
  const auto it = std::lower_bound(t.stamps.begin(), t.stamps.end(), stamp);
  std::size_t i = static_cast<std::size_t>(it - t.stamps.begin());
  if (i >= t.size()) i = t.size() - 1;
  if (i > 0 && std::abs(t.stamps[i - 1] - stamp) < std::abs(t.stamps[i] - stamp)) --i;
  return t.poses[i];
}

}  // namespace

int main(int argc, char** argv) try {
  std::vector<std::string> datasets;
  std::vector<double> seconds = {2, 3, 5};
  bool warp = aploop::vo::TrackerOptions{}.rotation_warp;
  aploop::vo::ViRefineOptions refine;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help") {
      std::cout << "usage: vo_vi_init DATASET... [--seconds 2,3,5] [--rotation-warp on|off]\n"
                   "       [--accel-bias-sigma S] [--vo-position-sigma M]\n"
                   "example: build/bench/vo_vi_init out/data/square-heading-1\n";
      return 0;
    }
    if (a == "--seconds" && i + 1 < argc) {
      seconds.clear();
      std::stringstream ss(argv[++i]);
      for (std::string s; std::getline(ss, s, ',');) seconds.push_back(std::stod(s));
    } else if (a == "--vo-position-sigma" && i + 1 < argc) {
      refine.vo_position_sigma = std::stod(argv[++i]);
    } else if (a == "--accel-bias-sigma" && i + 1 < argc) {
      refine.accel_bias_sigma = std::stod(argv[++i]);
    } else if (a == "--rotation-warp" && i + 1 < argc) {
      warp = std::string(argv[++i]) == "on";
    } else if (!a.empty() && a[0] == '-') {
      throw aploop::Error("vo_vi_init: unknown option " + a);
    } else {
      datasets.push_back(a);
    }
  }
  aploop::require(!datasets.empty(), "vo_vi_init: need at least one dataset");
  std::printf(
      "| dataset | window [s] | keyframes | linear scale err [%%] | refined scale err [%%] "
      "| refined sigma [%%] | gravity err [deg] | accel bias [m/s^2] |\n"
      "|---|---|---|---|---|---|---|---|\n");
  for (const auto& dir : datasets) {
    auto dataset = aploop::vo::open_euroc(dir);
    aploop::require(dataset.has_imu && dataset.groundtruth_tum.has_value(),
                    "vo_vi_init: " + dir + " needs an IMU and groundtruth.tum");
    const auto gt = aploop::eval::read_trajectory(*dataset.groundtruth_tum);
    aploop::vo::EurocFrameSource frames(dataset);
    aploop::vo::RunOptions options;
    options.use_imu = false;  // the VO alone, up to scale
    options.odometry.tracker.rotation_warp = warp;
    const auto r = aploop::vo::run_vo(frames, *dataset.camera, dataset.T_body_cam,
                                      dataset.imu.samples, options);
    const auto& vo = r.vo_trajectory;
    const std::string name = std::filesystem::path(dir).filename().string();
    for (double T : seconds) {
      std::vector<aploop::vo::ViKeyframe> kf;
      std::vector<Eigen::Isometry3d> truth;
      double next = vo.empty() ? 0 : vo.stamps.front();
      for (std::size_t i = 0; i < vo.size(); ++i) {
        if (vo.stamps[i] > vo.stamps.front() + T + 1e-9) break;
        if (vo.stamps[i] + 1e-9 < next) continue;
        kf.push_back({vo.stamps[i], vo.poses[i].linear(), vo.poses[i].translation()});
        truth.push_back(nearest(gt, vo.stamps[i]));
        next = vo.stamps[i] + 0.2;
      }
      if (kf.size() < 3) {
        std::printf("| %s | %.0f | %zu | too few keyframes | | | | |\n", name.c_str(), T,
                    kf.size());
        continue;
      }
      const Eigen::Matrix3d R_gt_vo = truth[0].linear() * kf[0].R_vo_body.transpose();
      double num = 0, den = 0;
      for (std::size_t k = 1; k < kf.size(); ++k) {
        const Eigen::Vector3d a = R_gt_vo * (kf[k].p_vo_body - kf[0].p_vo_body);
        num += a.dot(truth[k].translation() - truth[0].translation());
        den += a.squaredNorm();
      }
      const double s_true = num / den;
      const Eigen::Vector3d g_true = R_gt_vo.transpose() * Eigen::Vector3d(0, 0, -9.81);
      try {
        const auto lin = aploop::vo::initialise_visual_inertial(kf, dataset.imu.samples);
        const auto ref =
            aploop::vo::refine_visual_inertial(kf, dataset.imu.samples, lin, {}, refine);
        const double g_err =
            std::acos(
                std::clamp(ref.state.gravity_vo.normalized().dot(g_true.normalized()), -1.0, 1.0)) *
            180.0 / kPi;
        std::printf("| %s | %.0f | %zu | %.2f | %.2f | %.2f | %.2f | %.3f |\n", name.c_str(), T,
                    kf.size(), 100 * (lin.scale / s_true - 1), 100 * (ref.state.scale / s_true - 1),
                    100 * ref.scale_sigma / s_true, g_err, ref.accel_bias.norm());
      } catch (const aploop::Error& e) {
        std::printf("| %s | %.0f | %zu | refused: %s | | | | |\n", name.c_str(), T, kf.size(),
                    e.what());
      }
    }
  }
  return 0;
} catch (const std::exception& e) {
  std::cerr << e.what() << "\n";
  return 2;
}
