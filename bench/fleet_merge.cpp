// Fleet map merging (issue 13): three robots (two WheelPi at 0.3 m, one
// FlyPi at 1.2 m) on different but overlapping paths in the office and
// indoor worlds, their keyframes merged by fleet::Merger.
//
// Two kinds of run:
// - synthetic (--runs N, default 100 per world): keyframes from the world's
//   geometry (fleet/synthetic_keyframes.hpp: ray-cast visibility, random
//   descriptors perturbed per view), the real place recognition,
//   verification and pose graph; every non-reference robot passes once
//   through a similar-looking room (for 1.5 s it sees exactly what the first
//   robot sees at a random place of its path), random odometry frames and
//   scales per robot and seed.
// - end to end (--e2e-runs M, default 1 per world): sim renders the
//   omnidirectional images (cata480) along each path, EVO (vo::Odometry,
//   monocular) runs per robot, fleet::KeyframeProducer makes the keyframes
//   (ORB on the omnidirectional image). The true frame of each EVO session
//   is its trajectory's Sim(3) alignment to the ground truth (Umeyama), so
//   the frame error includes EVO's own drift.
// Frame errors are against the truth in the common frame (the first
// robot's); translation in metres and as % of the robot's travelled
// distance. A "wrong merge" is any moment a merged frame is off by more
// than 5 degrees or 0.5 m.
//
//   build/bench/fleet_merge --out DIR [--runs 100] [--e2e-runs 1] [--worlds office,indoor]

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>
#include <sstream>

#include "aploop/camera/catalog.hpp"
#include "aploop/core/image_io.hpp"
#include "aploop/core/log.hpp"
#include "aploop/core/output.hpp"
#include "aploop/core/stats.hpp"
#include "aploop/core/stopwatch.hpp"
#include "aploop/fleet/keyframe_producer.hpp"
#include "aploop/fleet/merger.hpp"
#include "aploop/fleet/synthetic_fleet.hpp"
#include "aploop/fleet/synthetic_keyframes.hpp"
#include "aploop/sim/flight_trajectory.hpp"
#include "aploop/sim/renderer.hpp"
#include "aploop/sim/scene_catalog.hpp"
#include "aploop/vo/odometry.hpp"
#include "bench_cli.hpp"

namespace fs = std::filesystem;
using namespace aploop;
using fleet::Sim3;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// The scenario (paths, frames, distractors) is fleet/synthetic_fleet.hpp's,
// which `aploop fleet replay` publishes too.
using Plan = fleet::FleetPlan;
std::vector<Plan> plans(const std::string& world, double duration) {
  return fleet::fleet_plans(world, duration);
}

Eigen::Isometry3d pose_at(const sim::PathDesign& path, double t) {
  const sim::Waypoint w = path(t);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(w.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = w.position;
  return T;
}

struct RobotTruth {
  fleet::SessionKey key;
  Sim3 T_world_odom;
  double travelled = 0;  // [m] over the session's keyframes
  double overlap = NAN;  // first keyframe stamp sharing >= 20 landmarks with another robot
  double start = 0;
};

struct FrameError {
  double rotation_deg = NAN, translation_m = NAN, translation_pct = NAN, scale_pct = NAN;
};

FrameError frame_error(const Sim3& estimate, const Sim3& T_world_ref, const RobotTruth& r) {
  const Sim3 truth = T_world_ref.inverse() * r.T_world_odom;
  const fleet::Sim3Difference d = difference(truth, estimate);
  FrameError e;
  e.rotation_deg = d.rotation_rad * kDeg;
  // Translation is measured where the frame puts the robot's keyframes
  // (position_error below): the error of the frame's origin would depend on
  // where the robot's odometry happens to have its origin.
  e.scale_pct = 100 * (std::exp(d.log_scale) - 1);
  return e;
}

// Worst distance [m, world] between where the estimated and the true frame
// put the robot's keyframe positions.
double position_error(const Sim3& estimate, const Sim3& T_world_ref, const RobotTruth& r,
                      const std::vector<Eigen::Vector3d>& odom_positions) {
  double worst = 0;
  for (const auto& p : odom_positions)
    worst = std::max(worst, (T_world_ref * (estimate * p) - r.T_world_odom * p).norm());
  return worst;
}

// Per run and session, where the time between the overlap and the merge
// goes (--timeline): the first verified match that agrees with the truth
// (with any session, and with one already merged, i.e. a hypothesis), and
// how many true and false matches with merged sessions came before the
// merge. A match is false when it is off the truth by more than 5 deg, 10 %
// scale or 0.5 m where it puts the keyframe (the wrong-merge bound; an
// earlier version tested rotation and scale only, and counted a look-alike
// room at a similar heading as true). Hypotheses count from both sides: the
// session's own new keyframes, and merged sessions' new keyframes matching
// one of its held keyframes (most of a look-alike room's hypotheses).
struct Timeline {
  double first_true_any = NAN, first_true_merged = NAN;
  int true_merged = 0, false_merged = 0, true_any = 0;
  int keyframes_before_merge = 0;
};

// Whether a verified match T_other_this of keyframe `kf` (of session `self`)
// agrees with the truth (see Timeline).
bool true_match(const Sim3& T_other_this, const RobotTruth& self, const RobotTruth& other,
                const fleet::Keyframe& kf) {
  const Sim3 T_true = other.T_world_odom.inverse() * self.T_world_odom;
  const fleet::Sim3Difference d = difference(T_true, T_other_this);
  const Eigen::Vector3d cam = kf.T_odom_cam().translation();
  const double metres = other.T_world_odom.scale * (T_true * cam - T_other_this * cam).norm();
  return d.rotation_rad * kDeg < 5 && d.log_scale < 0.1 && metres < 0.5;
}

struct RunResult {
  std::string world;
  unsigned seed = 0;
  bool e2e = false;
  bool wrong_merge = false;
  std::map<std::string, FrameError> errors;  // per robot (session) key string
  std::map<std::string, double> merge_time;  // stamp - start
  std::map<std::string, double> overlap_to_merge;
  std::map<std::string, bool> merged;
  std::vector<double> point_errors;  // [m]
  double seconds = 0;
  std::size_t keyframes = 0, rejected = 0, verified = 0;
  fleet::MergedMap map;
  Sim3 T_world_ref;
  std::map<std::string, std::vector<Eigen::Vector3d>> true_paths;
  std::map<std::string, Timeline> timeline;
};

struct Robots {
  std::vector<std::vector<fleet::Keyframe>> keyframes;
  std::vector<RobotTruth> truth;
  std::map<std::int64_t, Eigen::Vector3d> landmark_world;  // synthetic only: id -> world
};

std::vector<fleet::Keyframe> interleave(const std::vector<std::vector<fleet::Keyframe>>& robots) {
  std::vector<fleet::Keyframe> all;
  for (const auto& r : robots) all.insert(all.end(), r.begin(), r.end());
  std::stable_sort(all.begin(), all.end(),
                   [](const auto& a, const auto& b) { return a.stamp < b.stamp; });
  return all;
}

// First stamp at which a keyframe of robot i shares >= 20 true landmarks
// (map point ids without the alias offset) with an earlier keyframe of
// another robot.
void first_overlaps(Robots& robots) {
  std::vector<std::vector<std::set<std::int64_t>>> ids(robots.keyframes.size());
  for (std::size_t i = 0; i < robots.keyframes.size(); ++i)
    for (const auto& kf : robots.keyframes[i]) {
      std::set<std::int64_t> s;
      for (const auto& p : kf.map_points)
        if (p.id < fleet::kAliasIdOffset) s.insert(p.id);
      ids[i].push_back(std::move(s));
    }
  for (std::size_t i = 0; i < robots.keyframes.size(); ++i)
    for (std::size_t k = 0; k < robots.keyframes[i].size() && std::isnan(robots.truth[i].overlap);
         ++k)
      for (std::size_t j = 0; j < robots.keyframes.size() && std::isnan(robots.truth[i].overlap);
           ++j) {
        if (j == i) continue;
        for (std::size_t l = 0; l < robots.keyframes[j].size(); ++l) {
          if (robots.keyframes[j][l].stamp > robots.keyframes[i][k].stamp) break;
          int common = 0;
          for (std::int64_t id : ids[i][k]) common += static_cast<int>(ids[j][l].count(id));
          if (common >= 20) {
            robots.truth[i].overlap = robots.keyframes[i][k].stamp;
            break;
          }
        }
      }
}

// --ablation: the consistency rules off (any two agreeing hypotheses merge a
// frame, from anywhere, however many conflict), to show what the distractor
// rooms would do without them.
bool g_ablation = false;
// --no-distrust: keyframes of contradicted matches still give hypotheses
// (the rule before MergerOptions::distrust_contradicted), for comparison.
bool g_no_distrust = false;

RunResult merge(const std::string& world, unsigned seed, bool e2e, Robots& robots) {
  RunResult out;
  out.world = world;
  out.seed = seed;
  out.e2e = e2e;
  const Stopwatch watch;
  fleet::MergerOptions options;
  if (g_ablation) {
    options.min_independent_distance = 0;
    options.dominance = 1;
  }
  if (g_no_distrust) options.distrust_contradicted = false;
  fleet::Merger merger(options);
  const auto all = interleave(robots.keyframes);
  std::map<fleet::SessionKey, const RobotTruth*> truth;
  for (const auto& t : robots.truth) truth[t.key] = &t;
  if (log::enabled(log::Level::debug))
    for (const auto& x : robots.truth)
      for (const auto& y : robots.truth) {
        const Sim3 T = x.T_world_odom.inverse() * y.T_world_odom;
        APLOOP_LOG(debug, "truth: " + x.key.str() + " <- " + y.key.str() + " rotation " +
                              std::to_string(Eigen::AngleAxisd(T.R).angle() * kDeg) +
                              " deg, scale " + std::to_string(T.scale));
      }
  std::map<fleet::SessionKey, std::vector<Eigen::Vector3d>> positions;
  const fleet::SessionKey ref_key{all.front().robot, all.front().session};
  out.T_world_ref = truth.at(ref_key)->T_world_odom;
  for (const auto& kf : all) {
    const fleet::SessionKey key{kf.robot, kf.session};
    std::set<fleet::SessionKey> merged_before;
    for (const auto& f : merger.frames())
      if (f.merged) merged_before.insert(f.key);
    const fleet::AddResult added = merger.add(kf);
    if (key != ref_key && !merged_before.count(key) && truth.count(key)) {
      Timeline& tl = out.timeline[key.str()];
      ++tl.keyframes_before_merge;
      for (const fleet::VerifiedMatch& m : added.matches) {
        if (!truth.count(m.other)) continue;
        const bool ok = true_match(m.T_other_this, *truth.at(key), *truth.at(m.other), kf);
        if (ok && std::isnan(tl.first_true_any)) tl.first_true_any = kf.stamp;
        tl.true_any += ok;
        if (!merged_before.count(m.other)) continue;
        if (ok && std::isnan(tl.first_true_merged)) tl.first_true_merged = kf.stamp;
        (ok ? tl.true_merged : tl.false_merged) += 1;
      }
    }
    // A merged session's keyframe matching a held keyframe of a session
    // not merged yet: a hypothesis for that session too.
    if (merged_before.count(key) && truth.count(key))
      for (const fleet::VerifiedMatch& m : added.matches) {
        if (m.other == ref_key || merged_before.count(m.other) || !truth.count(m.other)) continue;
        Timeline& tl = out.timeline[m.other.str()];
        const bool ok = true_match(m.T_other_this, *truth.at(key), *truth.at(m.other), kf);
        if (ok && std::isnan(tl.first_true_merged)) tl.first_true_merged = kf.stamp;
        (ok ? tl.true_merged : tl.false_merged) += 1;
      }
    positions[{kf.robot, kf.session}].push_back(kf.T_odom_body.translation());
    for (const auto& f : merger.frames()) {
      if (!f.merged || !truth.count(f.key)) continue;
      const double pe =
          position_error(f.T_common_session, out.T_world_ref, *truth.at(f.key), positions[f.key]);
      const FrameError e = frame_error(f.T_common_session, out.T_world_ref, *truth.at(f.key));
      if (pe > 0.5 || e.rotation_deg > 5) out.wrong_merge = true;
    }
  }
  out.seconds = watch.elapsed_ms() / 1000;
  {
    const auto& c = merger.counters();
    APLOOP_LOG(info, world + " seed " + std::to_string(seed) + ": " + std::to_string(c.keyframes) +
                         " keyframes, " + std::to_string(c.verifications) + " verifications, " +
                         std::to_string(c.verified) + " verified, " + std::to_string(c.hypotheses) +
                         " pending hypotheses, " + std::to_string(c.accepted) + " accepted, " +
                         std::to_string(c.rejected_inconsistent) + " rejected as inconsistent");
  }
  out.keyframes = merger.counters().keyframes;
  out.rejected = merger.counters().rejected_inconsistent;
  out.verified = merger.counters().verified;
  for (const auto& f : merger.frames()) {
    if (!truth.count(f.key)) continue;
    const RobotTruth& t = *truth.at(f.key);
    const std::string name = f.key.str();
    out.merged[name] = f.merged;
    if (!f.merged) continue;
    FrameError e = frame_error(f.T_common_session, out.T_world_ref, t);
    e.translation_m = position_error(f.T_common_session, out.T_world_ref, t, positions[f.key]);
    e.translation_pct = t.travelled > 0 ? 100 * e.translation_m / t.travelled : NAN;
    out.errors[name] = e;
    out.merge_time[name] = *f.merged_stamp - t.start;
    if (!std::isnan(t.overlap)) out.overlap_to_merge[name] = *f.merged_stamp - t.overlap;
  }
  out.map = merger.merged_map();
  for (const auto& p : out.map.points) {
    const auto it = robots.landmark_world.find(p.id);
    if (it == robots.landmark_world.end()) continue;
    out.point_errors.push_back((out.T_world_ref * p.position - it->second).norm());
  }
  return out;
}

double travelled(const std::vector<Eigen::Vector3d>& p) {
  double d = 0;
  for (std::size_t i = 1; i < p.size(); ++i) d += (p[i] - p[i - 1]).norm();
  return d;
}

using WorldData = fleet::SyntheticWorld;
WorldData make_world(const std::string& world) { return fleet::make_synthetic_world(world); }

Robots synthetic_robots(const WorldData& w, unsigned seed, bool distractors, double duration) {
  Robots robots;
  for (fleet::SyntheticFleetRobot& f : fleet::synthetic_fleet(w, seed, distractors, duration)) {
    RobotTruth t;
    t.key = {f.robot.robot, f.robot.session};
    t.T_world_odom = f.robot.T_world_odom;
    t.start = f.start;
    t.travelled = f.travelled;
    robots.truth.push_back(t);
    robots.keyframes.push_back(std::move(f.keyframes));
  }
  for (std::size_t i = 0; i < w.landmarks.positions.size(); ++i)
    robots.landmark_world[static_cast<std::int64_t>(i)] = w.landmarks.positions[i];
  first_overlaps(robots);
  return robots;
}

// Renders each robot's images, runs EVO and the keyframe producer.
struct DiagKeyframe {
  std::string robot;
  fleet::Keyframe kf;
  std::vector<Eigen::Vector3d> world_points;
};

// How ORB descriptors behave between robots on rendered frames: Hamming
// distances of true correspondences (features of two robots' keyframes
// whose surface points are within 3 cm), and of all other pairs.
void descriptor_diagnostic(const std::vector<DiagKeyframe>& d, std::ostream& log) {
  std::vector<double> true_d, other_d, same_d;
  std::mt19937 rng(1);
  int features = 0, with_depth = 0;
  for (const auto& k : d) {
    features += static_cast<int>(k.kf.features.size());
    for (const auto& f : k.kf.features) with_depth += f.has_depth();
  }
  for (std::size_t i = 0; i < d.size(); ++i)
    for (std::size_t j = i + 1; j < d.size(); ++j) {
      const bool same = d[i].robot == d[j].robot;
      for (std::size_t a = 0; a < d[i].kf.features.size(); ++a)
        for (std::size_t b = 0; b < d[j].kf.features.size(); ++b) {
          const int h =
              fleet::hamming(d[i].kf.features[a].descriptor, d[j].kf.features[b].descriptor);
          if ((d[i].world_points[a] - d[j].world_points[b]).norm() < 0.03)
            (same ? same_d : true_d).push_back(h);
          else if (!same && rng() % 200 == 0)
            other_d.push_back(h);
        }
    }
  log << "  descriptor diagnostic: " << d.size() << " keyframes, "
      << features / std::max<std::size_t>(d.size(), 1) << " features per keyframe ("
      << with_depth / std::max<std::size_t>(d.size(), 1)
      << " with depth); cross-robot true correspondences " << true_d.size() << ", Hamming median "
      << (true_d.empty() ? NAN : median(true_d)) << " p25 "
      << (true_d.empty() ? NAN : percentile(true_d, 25)) << "; other pairs median "
      << (other_d.empty() ? NAN : median(other_d)) << " p1 "
      << (other_d.empty() ? NAN : percentile(other_d, 1))
      << "; same robot, other keyframe: " << same_d.size() << ", median "
      << (same_d.empty() ? NAN : median(same_d)) << "\n";
}

Robots e2e_robots(const WorldData& w, const std::string& world, double duration, double rate_hz,
                  std::map<std::string, std::vector<Eigen::Vector3d>>& true_paths,
                  std::ostream& log) {
  Robots robots;
  std::vector<DiagKeyframe> diag;
  const auto mounted = camera::make_camera("cata480");
  sim::RenderOptions render_options;
  render_options.supersampling = 1;
  const sim::Renderer renderer(w.spec.scene, mounted, render_options);
  for (const Plan& plan : plans(world, duration)) {
    const Stopwatch watch;
    vo::Odometry odometry(*mounted.model, mounted.T_body_cam, {});
    fleet::KeyframeProducer producer(plan.robot, 1, *mounted.model, mounted.T_body_cam);
    std::vector<fleet::Keyframe> kfs;
    std::map<std::uint64_t, std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>> pairs;
    std::size_t k = 0;
    for (double t = plan.t0; t <= plan.t1 + 1e-9; t += 1.0 / rate_hz, ++k) {
      const Eigen::Isometry3d T_world_body = pose_at(plan.path, t);
      const auto frame = renderer.render(T_world_body, k, t);
      const auto r = odometry.process(t, frame.image);
      if (auto kf = producer.add(t, frame.image, r, odometry)) {
        // The true surface point of each feature (ray cast from the true
        // camera pose): for the descriptor-distance diagnostic.
        const Eigen::Isometry3d T_world_cam = T_world_body * mounted.T_body_cam;
        std::vector<Eigen::Vector3d> pts;
        for (const auto& f : kf->features) {
          const Eigen::Vector3d dir = T_world_cam.linear() * f.bearing;
          const auto hit = w.spec.scene.intersect(T_world_cam.translation(), dir, 1e-6, 50);
          pts.push_back(hit ? Eigen::Vector3d(T_world_cam.translation() + hit->t * dir)
                            : Eigen::Vector3d::Constant(1e9));
        }
        diag.push_back({plan.robot, *kf, std::move(pts)});
        pairs[kf->session].emplace_back(kf->T_odom_body.translation(), T_world_body.translation());
        true_paths[plan.robot].push_back(T_world_body.translation());
        kfs.push_back(std::move(*kf));
      }
    }
    log << "  " << world << " " << plan.robot << ": " << k << " frames rendered + EVO in "
        << watch.elapsed_ms() / 1000 << " s, " << kfs.size() << " keyframes, " << pairs.size()
        << " session(s)\n";
    for (const auto& [session, pp] : pairs) {
      if (pp.size() < 3) continue;
      Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(pp.size())), dst = src;
      std::vector<Eigen::Vector3d> world_positions;
      for (std::size_t i = 0; i < pp.size(); ++i) {
        src.col(static_cast<Eigen::Index>(i)) = pp[i].first;
        dst.col(static_cast<Eigen::Index>(i)) = pp[i].second;
        world_positions.push_back(pp[i].second);
      }
      RobotTruth t;
      t.key = {plan.robot, session};
      t.T_world_odom = Sim3::from_matrix(Eigen::umeyama(src, dst, true));
      double sq = 0;
      for (std::size_t i = 0; i < pp.size(); ++i)
        sq += (t.T_world_odom * pp[i].first - pp[i].second).squaredNorm();
      log << "  " << plan.robot << "#" << session << ": " << pp.size()
          << " keyframes, EVO trajectory vs truth after Sim(3) alignment: RMS "
          << std::sqrt(sq / static_cast<double>(pp.size())) << " m, scale " << t.T_world_odom.scale
          << " m per VO unit";
      std::vector<double> point_err;
      for (const auto& d : diag) {
        if (d.robot != plan.robot || d.kf.session != session) continue;
        for (std::size_t i = 0; i < d.kf.features.size(); ++i) {
          const auto& f = d.kf.features[i];
          if (!f.has_depth() || d.world_points[i].x() > 1e8) continue;
          point_err.push_back(
              (t.T_world_odom * (d.kf.T_odom_cam() * f.point_cam()) - d.world_points[i]).norm());
        }
      }
      log << "; feature points vs ray-cast truth: median "
          << (point_err.empty() ? NAN : median(point_err)) << " m\n";
      t.travelled = travelled(world_positions);
      t.start = plan.t0;
      // Overlap is not known without landmark identities: the sessions
      // start inside the shared room, so count from the robot's start.
      t.overlap = plan.t0;
      robots.truth.push_back(t);
    }
    robots.keyframes.push_back(std::move(kfs));
  }
  descriptor_diagnostic(diag, log);
  return robots;
}

// Top view of the merged map in the world frame: points per robot, the
// estimated keyframe paths (thick) over the true ones (thin, grey).
cv::Mat draw_map(const RunResult& r, const WorldData& w, const std::string& title,
                 const std::map<std::string, std::vector<Eigen::Vector3d>>& true_paths) {
  const double xmax = r.world == "office" ? 6.2 : 4.2, ymax = r.world == "office" ? 4.2 : 3.2;
  const double px = 80;  // pixels per metre
  const int W = static_cast<int>(2 * xmax * px), H = static_cast<int>(2 * ymax * px) + 44;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto to_px = [&](const Eigen::Vector3d& p) {
    return cv::Point(static_cast<int>((p.x() + xmax) * px),
                     44 + static_cast<int>((ymax - p.y()) * px));
  };
  for (const auto& b : w.spec.scene.boxes)
    if (b.max.z() - b.min.z() < 10 && (b.max - b.min).head<2>().maxCoeff() < 20)
      cv::rectangle(img, to_px({b.min.x(), b.max.y(), 0}), to_px({b.max.x(), b.min.y(), 0}),
                    cv::Scalar(200, 200, 200), 1);
  for (const auto& c : w.spec.scene.cylinders)
    cv::circle(img, to_px({c.centre.x(), c.centre.y(), 0}), static_cast<int>(c.radius * px),
               cv::Scalar(200, 200, 200), 1);
  const std::vector<cv::Scalar> colours = {
      {200, 90, 20}, {30, 140, 30}, {30, 30, 210}, {150, 50, 150}};
  std::map<std::string, std::size_t> index;
  for (const auto& p : r.map.paths) index.emplace(p.key.robot, index.size());
  for (const auto& p : r.map.points) {
    const cv::Scalar c = colours[index[p.key.robot] % colours.size()];
    cv::circle(img, to_px(r.T_world_ref * p.position), 1, c * 0.6 + cv::Scalar(100, 100, 100), -1);
  }
  for (const auto& [robot, path] : true_paths)
    for (std::size_t i = 1; i < path.size(); ++i)
      cv::line(img, to_px(path[i - 1]), to_px(path[i]), cv::Scalar(150, 150, 150), 1, cv::LINE_AA);
  int y = 18;
  for (const auto& p : r.map.paths) {
    const cv::Scalar c = colours[index[p.key.robot] % colours.size()];
    for (std::size_t i = 1; i < p.positions.size(); ++i)
      cv::line(img, to_px(r.T_world_ref * p.positions[i - 1].second),
               to_px(r.T_world_ref * p.positions[i].second), c, 2, cv::LINE_AA);
    cv::putText(img, p.key.str(), cv::Point(10 + 160 * static_cast<int>(index[p.key.robot]), y),
                cv::FONT_HERSHEY_SIMPLEX, 0.5, c, 1, cv::LINE_AA);
  }
  cv::putText(img, title, cv::Point(10, 34), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  return img;
}

std::string num(double v, int digits = 2) {
  if (std::isnan(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::string summary(const std::vector<double>& v, int digits = 2) {
  if (v.empty()) return "-";
  return num(median(v), digits) + " / " + num(*std::max_element(v.begin(), v.end()), digits);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fleet map merging: frame errors, merged-map error, time to merge (issue 13)"};
  std::string out_dir, worlds_arg = "office,indoor";
  int runs = 100, e2e_runs = 1, first_seed = 1;
  double duration = 40, e2e_duration = 24, rate_hz = 30;
  app.add_option("--out", out_dir, "Output folder (results.md, map PNGs)")->required();
  app.add_option("--runs", runs, "Synthetic seeded runs per world (with distractor rooms)");
  app.add_option("--first-seed", first_seed, "Seed of the first synthetic run (to rerun one)");
  app.add_option("--e2e-runs", e2e_runs, "End-to-end runs per world (render + EVO); 0 = none");
  app.add_option("--duration", duration, "Synthetic sequence length [s]");
  app.add_option("--e2e-duration", e2e_duration, "End-to-end sequence length [s]");
  app.add_option("--rate", rate_hz, "End-to-end frame rate [Hz]");
  app.add_option("--worlds", worlds_arg, "Comma-separated worlds");
  bool verbose = false, timeline = false;
  app.add_flag("--timeline", timeline,
               "Also write timeline.csv: per run and session, overlap, first true verified "
               "match, first with a merged session, merge");
  app.add_flag("--ablation", g_ablation,
               "Consistency rules off (no independence, no dominance): what distractors do then");
  app.add_flag("--no-distrust", g_no_distrust,
               "Contradicted keyframes still give hypotheses (the rule before; to compare)");
  app.add_flag("--verbose", verbose, "Log every verification (stderr)");
  app.footer("Example: build/bench/fleet_merge --out /tmp/fleet --runs 100 --e2e-runs 1");
  if (auto code = bench::parse_command_line(app, argc, argv)) return *code;
  try {
    if (verbose) log::set_level(log::Level::debug);
    fs::create_directories(out_dir);
    std::vector<std::string> worlds;
    std::stringstream ws(worlds_arg);
    for (std::string w; std::getline(ws, w, ',');) worlds.push_back(w);
    std::ostringstream md, tl_csv;
    tl_csv << "world,seed,session,overlap,first_true_match,first_true_with_merged,merge,"
              "true_matches,true_with_merged,false_with_merged,keyframes_before_merge\n";
    for (const std::string& world : worlds) {
      const WorldData w = make_world(world);
      std::cerr << world << ": " << w.landmarks.positions.size() << " landmarks\n";
      std::vector<RunResult> results;
      for (int s = first_seed; s < first_seed + runs; ++s) {
        Robots robots = synthetic_robots(w, static_cast<unsigned>(s), true, duration);
        results.push_back(merge(world, static_cast<unsigned>(s), false, robots));
        for (const RobotTruth& t : robots.truth) {
          const RunResult& r = results.back();
          const auto it = r.timeline.find(t.key.str());
          if (it == r.timeline.end()) continue;
          const Timeline& x = it->second;
          const auto m = r.overlap_to_merge.find(t.key.str());
          tl_csv << world << ',' << s << ',' << t.key.str() << ',' << num(t.overlap, 3) << ','
                 << num(x.first_true_any, 3) << ',' << num(x.first_true_merged, 3) << ','
                 << (m == r.overlap_to_merge.end() ? "-" : num(t.overlap + m->second, 3)) << ','
                 << x.true_any << ',' << x.true_merged << ',' << x.false_merged << ','
                 << x.keyframes_before_merge << '\n';
        }
        if (s == first_seed) {
          std::map<std::string, std::vector<Eigen::Vector3d>> true_paths;
          for (const Plan& p : plans(world, duration))
            for (const auto& [t, T] : fleet::keyframe_poses(p.path, p.t0, p.t1, 0.05, 0.25, 15))
              true_paths[p.robot].push_back(T.translation());
          write_image(
              fs::path(out_dir) / ("merged_map_" + world + "_synthetic.png"),
              draw_map(results.back(), w, world + ", synthetic keyframes, seed 1", true_paths));
        }
      }
      for (int s = 1; s <= e2e_runs; ++s) {
        std::map<std::string, std::vector<Eigen::Vector3d>> true_paths;
        Robots robots = e2e_robots(w, world, e2e_duration, rate_hz, true_paths, std::cerr);
        results.push_back(merge(world, static_cast<unsigned>(s), true, robots));
        if (s == 1)
          write_image(fs::path(out_dir) / ("merged_map_" + world + "_e2e.png"),
                      draw_map(results.back(), w, world + ", rendered + EVO", true_paths));
      }
      // Tables: per kind of run, per robot: median / max over runs.
      for (bool e2e : {false, true}) {
        std::map<std::string, std::vector<double>> rot, tr, trp, sc, tm, otm;
        std::vector<double> pe_med, pe_p95, secs;
        int n = 0, wrong = 0;
        std::map<std::string, int> merged, seen;
        for (const RunResult& r : results) {
          if (r.e2e != e2e) continue;
          ++n;
          wrong += r.wrong_merge;
          secs.push_back(r.seconds);
          for (const auto& [k, m] : r.merged) {
            ++seen[k];
            merged[k] += m;
          }
          for (const auto& [k, e] : r.errors) {
            if (r.merge_time.at(k) == 0 && e.rotation_deg == 0) continue;  // the reference
            rot[k].push_back(e.rotation_deg);
            tr[k].push_back(e.translation_m);
            trp[k].push_back(e.translation_pct);
            sc[k].push_back(std::abs(e.scale_pct));
          }
          for (const auto& [k, t] : r.merge_time)
            if (t > 0) tm[k].push_back(t);
          for (const auto& [k, t] : r.overlap_to_merge) otm[k].push_back(t);
          if (!r.point_errors.empty()) {
            pe_med.push_back(median(r.point_errors));
            pe_p95.push_back(percentile(r.point_errors, 95));
          }
        }
        if (n == 0) continue;
        md << "\n**" << world << ", "
           << (e2e ? "end to end (rendered + EVO)" : "synthetic keyframes + distractor room")
           << "**: " << n << " run(s), wrong merges: " << wrong << ", merge time per run "
           << summary(secs, 3) << " s (median / max)";
        if (!pe_med.empty())
          md << ", merged-map point error median " << summary(pe_med, 3) << " m, p95 "
             << summary(pe_p95, 3) << " m";
        md << "\n\n| session | merged | rotation [deg] | translation [m] | translation [% "
              "travelled] "
              "| scale [%] | start -> merge [s] | overlap -> merge [s] |\n"
              "|---|---|---|---|---|---|---|---|\n";
        for (const auto& [k, c] : seen)
          md << "| " << k << " | " << merged[k] << "/" << c << " | " << summary(rot[k]) << " | "
             << summary(tr[k], 3) << " | " << summary(trp[k]) << " | " << summary(sc[k]) << " | "
             << summary(tm[k], 1) << " | " << summary(otm[k], 1) << " |\n";
      }
      std::cerr << md.str();
    }
    write_text_atomically(fs::path(out_dir) / "results.md", md.str());
    if (timeline) write_text_atomically(fs::path(out_dir) / "timeline.csv", tl_csv.str());
    std::cout << md.str();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fleet_merge: %s\n", e.what());
    return 2;
  }
  return 0;
}
