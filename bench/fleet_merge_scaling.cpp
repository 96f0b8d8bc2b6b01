// Fleet merge scaling without the middleware (issue 13): the robots of
// bench/fleet_scaling.sh (robot i replays the scenario's robot i mod 3 of
// seed 1 + i / 3 under the name r<i>, indoor world) fed to one
// fleet::Merger in stamp order, as a merging node receives them at real
// time. Per N it reports the merger's CPU time (this thread's, not wall
// clock: the machine may be shared) per keyframe, the time in
// Merger::merged_map() (the node publishes the map once a second), the
// keyframes held, and when each robot merged:
// - "sequence": stamp of the keyframe that merged it - its first stamp (what
//   the data allow, with an infinitely fast merger);
// - "node model": a single-threaded node that takes keyframe k at its stamp
//   or when it is done with k-1, whichever is later, and spends the measured
//   add() CPU time on it, plus merged_map() once per second: the merge time a
//   node on one free core would see (the DDS and decoding costs excluded).
// It also checks each merged frame against the truth (rotation, scale, worst
// keyframe position error in % of the distance travelled), so a faster
// merger that merges worse shows here.
//
//   build/bench/fleet_merge_scaling --robots 2,4,8 --duration 25
//   build/bench/fleet_merge_scaling --robots 8 --duration 300 --loops   # long stream

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "aploop/core/cpu_time.hpp"
#include "aploop/core/stats.hpp"
#include "aploop/fleet/merger.hpp"
#include "aploop/fleet/synthetic_fleet.hpp"
#include "bench_cli.hpp"

using namespace aploop;
using fleet::Sim3;

namespace {

struct Robot {
  std::string name;
  Sim3 T_world_odom;
  double travelled = 0;  // [m]
  std::vector<fleet::Keyframe> keyframes;
};

std::vector<Robot> make_robots(const fleet::SyntheticWorld& world, int n, double duration) {
  static const char* kinds[] = {"wheelpi1", "wheelpi2", "flypi"};
  std::vector<Robot> out;
  for (int i = 0; i < n; ++i) {
    const std::string kind = kinds[i % 3];
    const auto fleet =
        fleet::synthetic_fleet(world, static_cast<unsigned>(1 + i / 3), false, duration, 1, kind);
    for (const auto& f : fleet)
      if (f.robot.robot == kind) {
        Robot r{"r" + std::to_string(i), f.robot.T_world_odom, f.travelled, f.keyframes};
        for (auto& kf : r.keyframes) kf.robot = r.name;
        out.push_back(std::move(r));
      }
  }
  return out;
}

struct Error {
  double rotation_deg = 0, scale_pct = 0, translation_pct = 0;
};

// The estimated frame against the truth, in the reference robot's frame.
Error frame_error(const Robot& ref, const Robot& r, const Sim3& T_common_odom) {
  const Sim3 truth = ref.T_world_odom.inverse() * r.T_world_odom;
  const fleet::Sim3Difference d = fleet::difference(T_common_odom, truth);
  Error e;
  e.rotation_deg = d.rotation_rad * 180 / std::numbers::pi;
  e.scale_pct = 100 * std::abs(T_common_odom.scale / truth.scale - 1);
  double worst = 0;
  for (const auto& kf : r.keyframes) {
    const Eigen::Vector3d p = kf.T_odom_body.translation();
    worst = std::max(worst, (T_common_odom * p - truth * p).norm());
  }
  // Common units are the reference's odometry units: to metres.
  e.translation_pct = 100 * worst * ref.T_world_odom.scale / std::max(r.travelled, 1e-9);
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fleet merge scaling: N robots' keyframes fed to one Merger at real time"};
  std::vector<int> counts{2, 4, 8};
  double duration = 25;
  std::string world_name = "indoor";
  app.add_option("--robots", counts, "Robot counts")->delimiter(',')->capture_default_str();
  app.add_option("--duration", duration, "Scenario length [s]")->capture_default_str();
  app.add_option("--world", world_name, "office or indoor")->capture_default_str();
  fleet::MergerOptions options;
  app.add_option("--max-keyframes", options.max_keyframes_per_session,
                 "Memory bound: keyframes held per session")
      ->capture_default_str();
  app.add_option("--max-constraints", options.max_constraints_per_pair,
                 "Pose-graph constraints kept per pair of sessions")
      ->capture_default_str();
  app.add_option("--solve-every", options.solve_every, "Pose-graph solve every N constraints")
      ->capture_default_str();
  app.add_option("--max-candidates", options.place.max_candidates,
                 "Place candidates verified per keyframe")
      ->capture_default_str();
  app.footer("Example:\n  build/bench/fleet_merge_scaling --robots 2,4,8 --duration 25");
  if (auto rc = bench::parse_command_line(app, argc, argv)) return *rc;

  const fleet::SyntheticWorld world = fleet::make_synthetic_world(world_name);
  for (int n : counts) {
    const std::vector<Robot> robots = make_robots(world, n, duration);
    struct Item {
      double stamp;
      std::size_t robot, k;
    };
    std::vector<Item> order;
    for (std::size_t r = 0; r < robots.size(); ++r)
      for (std::size_t k = 0; k < robots[r].keyframes.size(); ++k)
        order.push_back({robots[r].keyframes[k].stamp, r, k});
    std::stable_sort(order.begin(), order.end(),
                     [](const Item& a, const Item& b) { return a.stamp < b.stamp; });

    fleet::Merger merger(options);
    std::vector<double> add_ms;
    double add_s = 0, map_s = 0, node_t = 0, next_publish = 0;
    std::size_t held_max = 0;
    std::map<std::string, double> first_arrival, node_merged;
    for (const Item& it : order) {
      const fleet::Keyframe& kf = robots[it.robot].keyframes[it.k];
      node_t = std::max(node_t, kf.stamp);
      first_arrival.try_emplace(kf.robot, kf.stamp);
      const double t0 = thread_cpu_seconds();
      const fleet::AddResult r = merger.add(kf);
      const double dt = thread_cpu_seconds() - t0;
      add_s += dt;
      add_ms.push_back(dt * 1e3);
      node_t += dt;
      for (const auto& key : r.merged) node_merged.try_emplace(key.robot, node_t);
      held_max = std::max(held_max, merger.stored_keyframes());
      if (node_t >= next_publish) {
        const double m0 = thread_cpu_seconds();
        const auto map = merger.merged_map();
        const double mt = thread_cpu_seconds() - m0;
        map_s += mt;
        node_t += mt;
        next_publish = node_t + 1.0;
      }
    }
    const auto& c = merger.counters();
    std::printf(
        "N=%d: %zu keyframes, add() %.2f s (p50 %.1f ms, p99 %.1f ms, max %.1f ms), "
        "merged_map %.2f s, held max %zu; verifications %zu (%zu passed), accepted %zu, "
        "solves %zu\n",
        n, c.keyframes, add_s, percentile(add_ms, 50), percentile(add_ms, 99),
        *std::max_element(add_ms.begin(), add_ms.end()), map_s, held_max, c.verifications,
        c.verified, c.accepted, c.optimisations);
    double worst_seq = 0, worst_node = 0;
    std::size_t merged = 0, within = 0;
    for (const Robot& r : robots) {
      const auto f = merger.frame({r.name, 1});
      if (!f || !f->merged) {
        std::printf("  %-3s not merged\n", r.name.c_str());
        continue;
      }
      ++merged;
      const double seq = *f->merged_stamp - f->first_stamp;
      const double node = node_merged.count(r.name) ? node_merged[r.name] - first_arrival[r.name]
                                                    : 0.0;  // the reference
      worst_seq = std::max(worst_seq, seq);
      worst_node = std::max(worst_node, node);
      const Error e = frame_error(robots[0], r, f->T_common_session);
      const bool ok = e.rotation_deg <= 1 && e.translation_pct <= 2 && e.scale_pct <= 2;
      within += ok;
      std::printf(
          "  %-3s merged: sequence %.1f s, node model %.1f s; %.3f deg, %.3f %%, scale "
          "%.2f %%%s\n",
          r.name.c_str(), seq, node, e.rotation_deg, e.translation_pct, e.scale_pct,
          ok ? "" : "  OUT OF BOUNDS");
    }
    std::printf(
        "  => %zu of %d merged, %zu within 1 deg / 2 %% / 2 %%; slowest first keyframe -> "
        "merged: sequence %.1f s, node model %.1f s\n",
        merged, n, within, worst_seq, worst_node);
  }
  return 0;
}
