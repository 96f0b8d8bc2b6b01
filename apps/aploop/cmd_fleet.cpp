// aploop fleet: map merging between robots as processes of their own
// (issue 13). `fleet merge` is the merging node (fleet::MergeNode) on the
// DDS domain of ROS_DOMAIN_ID; `fleet replay` publishes one robot of the
// synthetic fleet scenario (fleet/synthetic_fleet.hpp) as keyframes, a light
// stand-in for `aploop robot run` with keyframe_publish; `fleet compare`
// scores a merge summary against the truth files replay writes, and `fleet
// truth` writes such a file for a real robot run (its EVO trajectory aligned
// to the simulator's truth).
#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <thread>

#include "aploop/core/error.hpp"
#include "aploop/core/file_io.hpp"
#include "aploop/core/output.hpp"
#include "aploop/core/text.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/eval/alignment.hpp"
#include "aploop/eval/association.hpp"
#include "aploop/eval/trajectory.hpp"
#include "aploop/fleet/dds_transport.hpp"
#include "aploop/fleet/keyframe_msg.hpp"
#include "aploop/fleet/merge_node.hpp"
#include "aploop/fleet/synthetic_fleet.hpp"
#include "aploop/fleet/topic_names.hpp"
#include "command.hpp"
#include "fleet_cli.hpp"

namespace aploop::cli::cmd_fleet {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Steady = std::chrono::steady_clock;

// SIGTERM stops like Ctrl-C (a supervisor or a test script ends the node).
class SigtermScope {
 public:
  SigtermScope() : previous_(std::signal(SIGTERM, on_fleet_sigint)) {}
  ~SigtermScope() { std::signal(SIGTERM, previous_); }
  SigtermScope(const SigtermScope&) = delete;
  SigtermScope& operator=(const SigtermScope&) = delete;

 private:
  void (*previous_)(int);
};

void check_out(const std::string& out, bool overwrite, const std::string& what) {
  if (out.empty()) return;
  require(overwrite || !fs::exists(out), what + ": " + out + " exists (--overwrite replaces it)");
}

// ---- merge ----------------------------------------------------------------

struct MergeArgs {
  double duration = 0, takeover_silence = 3.0, publish_period = 1.0;
  std::string out, frame = "map";
  std::vector<std::string> robots;
  bool overwrite = false, quiet = false;
};

void merge(const MergeArgs& a) {
  require(a.duration >= 0, "fleet merge: --duration must be >= 0");
  check_out(a.out, a.overwrite, "fleet merge");
  fleet::MergeNodeOptions o;
  o.frame_id = a.frame;
  o.takeover_silence_s = a.takeover_silence;
  o.publish_period_s = a.publish_period;
  require_valid(o.validate("fleet merge"));
  auto transport = fleet::make_dds_transport({});
  fleet::MergeNode node(*transport, o);
  for (const std::string& r : a.robots) node.watch(r);
  if (!a.quiet)
    std::cerr << "fleet merge: on " << transport->describe()
              << ", keyframes on /<robot>/keyframes; "
              << "publishing " << o.tf_topic << " and " << o.map_topic << "\n";
  SigintScope sigint;
  SigtermScope sigterm;
  const auto start = Steady::now();
  std::size_t merged_before = 0;
  while (!g_interrupted && (a.duration == 0 || seconds_since(start) < a.duration)) {
    node.poll(seconds_since(start));
    std::size_t merged = 0;
    for (const auto& f : node.merger().frames()) merged += f.merged;
    if (!a.quiet && merged != merged_before)
      std::cerr << "fleet merge: " << std::fixed << std::setprecision(1) << seconds_since(start)
                << " s: " << merged << " of " << node.merger().frames().size()
                << " sessions merged\n";
    merged_before = merged;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const double elapsed = seconds_since(start);
  node.publish(elapsed);
  const std::string summary = node.summary_json(elapsed);
  if (!a.out.empty()) write_text_atomically(a.out, summary, {{}, a.overwrite});
  std::size_t merged = 0;
  for (const auto& f : node.merger().frames()) merged += f.merged;
  std::cout << "fleet merge: " << node.merger().counters().keyframes << " keyframes from "
            << node.robots().size() << " robots, " << merged << " of "
            << node.merger().frames().size() << " sessions merged in " << std::fixed
            << std::setprecision(1) << elapsed << " s" << (g_interrupted ? " (interrupted)" : "")
            << (a.out.empty() ? "" : ", summary in " + a.out) << "\n";
}

// ---- replay ---------------------------------------------------------------

struct ReplayArgs {
  std::string world = "indoor", robot, name, truth;
  unsigned seed = 1;
  double duration = 24, rate = 1, from = 0, until = -1, wait_matching = 10;
  std::uint64_t session = 1;
  bool distractors = false, overwrite = false, quiet = false;
};

json sim3_json(const fleet::Sim3& T) {
  const Eigen::Quaterniond q(T.R);
  return {{"rotation_xyzw", {q.x(), q.y(), q.z(), q.w()}},
          {"translation", {T.t.x(), T.t.y(), T.t.z()}},
          {"scale", T.scale}};
}

fleet::Sim3 sim3_from_json(const json& j) {
  fleet::Sim3 T;
  const auto& q = j.at("rotation_xyzw");
  T.R = Eigen::Quaterniond(q.at(3).get<double>(), q.at(0).get<double>(), q.at(1).get<double>(),
                           q.at(2).get<double>())
            .normalized()
            .toRotationMatrix();
  const auto& t = j.at("translation");
  T.t = {t.at(0).get<double>(), t.at(1).get<double>(), t.at(2).get<double>()};
  T.scale = j.at("scale").get<double>();
  return T;
}

void replay(const ReplayArgs& a) {
  require(a.rate > 0 && std::isfinite(a.rate), "fleet replay: --rate must be > 0");
  require(a.duration > 0, "fleet replay: --duration must be > 0");
  check_out(a.truth, a.overwrite, "fleet replay");
  const fleet::SyntheticWorld world = fleet::make_synthetic_world(a.world);
  const auto robots =
      fleet::synthetic_fleet(world, a.seed, a.distractors, a.duration, a.session, a.robot);
  const fleet::SyntheticFleetRobot* me = nullptr;
  std::string known;
  for (const auto& r : robots) {
    known += (known.empty() ? "" : ", ") + r.robot.robot;
    if (r.robot.robot == a.robot) me = &r;
  }
  require(me != nullptr, "fleet replay: --robot '" + a.robot + "' is not one of: " + known);
  const double until = a.until < 0 ? a.duration + 1 : a.until;
  std::vector<fleet::Keyframe> kfs;
  for (const fleet::Keyframe& kf : me->keyframes)
    if (kf.stamp >= a.from && kf.stamp < until) kfs.push_back(kf);
  // A restarted process numbers its keyframes from 0 again.
  for (std::size_t i = 0; i < kfs.size(); ++i) kfs[i].id = i;
  require(!kfs.empty(), "fleet replay: no keyframes of " + a.robot + " in [--from, --until)");
  // --name: the same path under another robot name (more robots than the scenario has).
  const std::string name = a.name.empty() ? a.robot : a.name;
  if (const std::string p = fleet::robot_name_problem(name); !p.empty())
    throw Error("fleet replay: --name '" + name + "': " + p);
  for (fleet::Keyframe& kf : kfs) kf.robot = name;
  if (!a.truth.empty()) {
    json t;
    t["robot"] = name;
    t["world"] = a.world;
    t["seed"] = a.seed;
    t["T_world_odom"] = sim3_json(me->robot.T_world_odom);
    json positions = json::array();
    double travelled = 0;
    for (std::size_t i = 0; i < kfs.size(); ++i) {
      const Eigen::Vector3d p = kfs[i].T_odom_body.translation();
      positions.push_back({p.x(), p.y(), p.z()});
      if (i)
        travelled +=
            me->robot.T_world_odom.scale * (p - kfs[i - 1].T_odom_body.translation()).norm();
    }
    t["odom_positions"] = positions;
    t["travelled_m"] = travelled;
    t["keyframes"] = kfs.size();
    t["first_stamp"] = kfs.front().stamp;
    write_text_atomically(a.truth, t.dump(1) + "\n", {{}, a.overwrite});
  }
  auto transport = fleet::make_dds_transport({});
  auto pub = transport->advertise<fleet::msg::Keyframe>(fleet::keyframe_topic(name),
                                                        fleet::keyframe_qos());
  SigintScope sigint;
  SigtermScope sigterm;
  if (a.wait_matching > 0 && !pub.wait_for_matched(1, a.wait_matching) && !a.quiet)
    std::cerr << "fleet replay: no subscriber after " << a.wait_matching
              << " s; publishing anyway\n";
  if (!a.quiet)
    std::cerr << "fleet replay: " << kfs.size() << " keyframes of " << name << " (" << a.world
              << ", seed " << a.seed << ") on " << pub.topic() << ", rate " << a.rate << "\n";
  const auto start = Steady::now();
  std::size_t sent = 0;
  for (const fleet::Keyframe& kf : kfs) {
    // Paced from --from, so processes started together keep the scenario's timing.
    const double at = (kf.stamp - a.from) / a.rate;
    while (!g_interrupted && seconds_since(start) < at)
      std::this_thread::sleep_for(
          std::chrono::duration<double>(std::min(0.05, at - seconds_since(start))));
    if (g_interrupted) break;
    pub.publish(fleet::to_message(kf));
    ++sent;
  }
  pub.wait_for_acknowledgments(2.0);
  std::cout << "fleet replay: sent " << sent << " of " << kfs.size() << " keyframes of " << name
            << (g_interrupted ? " (interrupted)" : "") << "\n";
}

// ---- compare --------------------------------------------------------------

struct CompareArgs {
  std::string summary;
  std::vector<std::string> truths;
  double max_rotation_deg = 1.0, max_translation_pct = 2.0, max_scale_pct = 2.0;
  std::string out;
  bool overwrite = false;
};

json read_json(const std::string& path) {
  try {
    return json::parse(read_text_file(path));
  } catch (const json::exception& e) {
    throw Error(path + ": not JSON: " + e.what());
  }
}

void compare(const CompareArgs& a, Context& ctx) {
  const json s = read_json(a.summary);
  struct Truth {
    std::string file;
    fleet::Sim3 T_world_odom;
    std::vector<Eigen::Vector3d> positions;
    double travelled = 0;
  };
  // The i-th truth file of a robot is its i-th session (in the order the
  // merging node first heard them).
  std::map<std::string, std::vector<Truth>> truths;
  try {
    for (const std::string& f : a.truths) {
      const json t = read_json(f);
      Truth tr{f, sim3_from_json(t.at("T_world_odom")), {}, t.at("travelled_m").get<double>()};
      for (const auto& p : t.at("odom_positions"))
        tr.positions.emplace_back(p.at(0).get<double>(), p.at(1).get<double>(),
                                  p.at(2).get<double>());
      truths[t.at("robot").get<std::string>()].push_back(std::move(tr));
    }
  } catch (const json::exception& e) {
    throw Error("fleet compare: a truth file lacks a field: " + std::string(e.what()));
  }
  std::map<std::string, std::vector<json>> sessions;
  for (const json& x : s.at("sessions")) sessions[x.at("robot").get<std::string>()].push_back(x);
  const Truth* ref = nullptr;
  for (const auto& [robot, list] : sessions)
    for (std::size_t i = 0; i < list.size(); ++i)
      if (list[i].value("reference", false) && truths.count(robot) && i < truths[robot].size())
        ref = &truths[robot][i];
  require(ref != nullptr, "fleet compare: " + a.summary + " has no reference session with a truth");
  bool ok = true;
  json report = json::array();
  for (const auto& [robot, list] : truths) {
    const auto& got = sessions[robot];
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Truth& t = list[i];
      json r = {{"robot", robot}, {"truth", t.file}};
      const bool latest = i + 1 == list.size();
      if (i >= got.size() || !got[i].value("merged", false)) {
        r["merged"] = false;
        if (latest) ok = false;  // an earlier session may stop before it merges
        std::cout << robot << " session " << i + 1 << ": not merged" << (latest ? " (FAIL)" : "")
                  << "\n";
        report.push_back(r);
        continue;
      }
      const fleet::Sim3 est = sim3_from_json(got[i].at("T_common_session"));
      const fleet::Sim3 truth = ref->T_world_odom.inverse() * t.T_world_odom;
      const fleet::Sim3Difference d = fleet::difference(truth, est);
      double worst = 0;
      for (const auto& p : t.positions)
        worst = std::max(worst, (ref->T_world_odom * (est * p) - t.T_world_odom * p).norm());
      const double rot = d.rotation_rad * 180 / std::numbers::pi;
      const double pct = t.travelled > 0 ? 100 * worst / t.travelled : 0;
      const double scale = 100 * std::abs(std::exp(d.log_scale) - 1);
      const bool good =
          rot <= a.max_rotation_deg && pct <= a.max_translation_pct && scale <= a.max_scale_pct;
      ok = ok && good;
      r.update({{"merged", true},
                {"rotation_deg", rot},
                {"translation_m", worst},
                {"translation_pct", pct},
                {"scale_pct", scale},
                {"within_bounds", good}});
      if (got[i].contains("merged_s"))
        r["seconds_to_merge"] =
            got[i]["merged_s"].get<double>() - got[i]["first_keyframe_s"].get<double>();
      std::cout << robot << " session " << i + 1 << ": rotation " << std::setprecision(3) << rot
                << " deg, translation " << worst << " m (" << pct << " % of " << t.travelled
                << " m), scale " << scale << " %" << (good ? "" : " (FAIL)") << "\n";
      report.push_back(r);
    }
  }
  if (!a.out.empty()) write_text_atomically(a.out, report.dump(2) + "\n", {{}, a.overwrite});
  std::cout << (ok ? "within bounds" : "NOT within bounds")
            << " (rotation <= " << a.max_rotation_deg
            << " deg, translation <= " << a.max_translation_pct
            << " % of travelled, scale <= " << a.max_scale_pct << " %)\n";
  if (!ok) ctx.exit_code = kExitNegative;
}

// ---- truth ----------------------------------------------------------------

struct TruthArgs {
  std::string robot, gt, est, out;
  double max_dt = 0.02;
  double from = -std::numeric_limits<double>::infinity();
  double until = std::numeric_limits<double>::infinity();
  bool overwrite = false;
};

// A robot run's odometry frame in the world: the Sim(3) that aligns its EVO
// trajectory (the frame its keyframes' T_odom_body are in) to the
// simulator's true trajectory. EVO's own drift is then part of what
// `fleet compare` measures, as in bench/fleet_merge's end-to-end runs.
void truth(const TruthArgs& a) {
  check_out(a.out, a.overwrite, "fleet truth");
  if (const std::string p = fleet::robot_name_problem(a.robot); !p.empty())
    throw Error("fleet truth: --robot '" + a.robot + "': " + p);
  const eval::Trajectory gt = eval::read_trajectory(a.gt);
  const eval::Trajectory est = eval::read_trajectory(a.est);
  // One odometry session: EVO restarts its frame when it loses tracking,
  // and the robot's keyframes then start a new session.
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (const auto& p : eval::associate(gt, est, a.max_dt))
    if (est.stamps[p.second] >= a.from && est.stamps[p.second] < a.until) pairs.push_back(p);
  require(pairs.size() >= 3, "fleet truth: " + a.est + " and " + a.gt + " share " +
                                 std::to_string(pairs.size()) +
                                 " stamps within --max-dt and --from/--until (need 3)");
  eval::Points src, dst;
  for (const auto& [g, e] : pairs) {
    src.push_back(est.poses[e].translation());
    dst.push_back(gt.poses[g].translation());
  }
  const eval::Similarity S = eval::align(src, dst, eval::Alignment::sim3);
  fleet::Sim3 T;
  T.R = S.rotation;
  T.t = S.translation;
  T.scale = S.scale;
  json t;
  t["robot"] = a.robot;
  t["T_world_odom"] = sim3_json(T);
  // At most 200 positions, evenly spread: compare takes the worst.
  json positions = json::array();
  const std::size_t step = std::max<std::size_t>(1, src.size() / 200);
  for (std::size_t i = 0; i < src.size(); i += step)
    positions.push_back({src[i].x(), src[i].y(), src[i].z()});
  double travelled = 0, rms = 0;
  for (std::size_t i = 0; i < dst.size(); ++i) {
    if (i) travelled += (dst[i] - dst[i - 1]).norm();
    rms += (S.apply(src[i]) - dst[i]).squaredNorm();
  }
  rms = std::sqrt(rms / static_cast<double>(dst.size()));
  t["odom_positions"] = positions;
  t["travelled_m"] = travelled;
  t["alignment_rms_m"] = rms;
  t["poses"] = pairs.size();
  write_text_atomically(a.out, t.dump(1) + "\n", {{}, a.overwrite});
  std::cout << "fleet truth: " << a.robot << ": " << pairs.size() << " poses, travelled "
            << format_fixed(travelled, 2) << " m, alignment rms " << format_fixed(rms, 3)
            << " m, scale " << format_fixed(S.scale, 4) << "\n";
}

void setup_fleet(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand(
      "fleet", "Map merging between robots over DDS: merge, replay, compare, truth");
  cmd->require_subcommand(1);
  cmd->footer(
      "Robots publish keyframes (aploop_msgs/msg/Keyframe) on /<robot>/keyframes; a merging\n"
      "node on the same ROS_DOMAIN_ID merges them. Example: aploop fleet merge --duration 60");

  auto m = std::make_shared<MergeArgs>();
  auto* mc =
      cmd->add_subcommand("merge", "The merging node: keyframes in, /tf and the merged map out");
  mc->add_option("--duration", m->duration, "Stop after this many seconds (0: at Ctrl-C)")
      ->capture_default_str();
  mc->add_option("--out,-o", m->out, "Write the summary (JSON) here when stopping");
  mc->add_option("--robots", m->robots, "Listen to these robots at once (discovery finds others)");
  mc->add_option("--frame", m->frame, "TF name of the common frame")->capture_default_str();
  mc->add_option("--takeover-silence", m->takeover_silence,
                 "Seconds a robot name's sender must be silent (or gone) before another "
                 "sender may take the name over")
      ->capture_default_str();
  mc->add_option("--publish-period", m->publish_period, "Seconds between /tf and map messages")
      ->capture_default_str();
  mc->add_flag("--overwrite", m->overwrite, "Replace an existing summary");
  mc->add_flag("--quiet", m->quiet, "No progress output");
  mc->footer(
      "Subscribes to every /<robot>/keyframes topic that discovery finds (robots may join late,\n"
      "leave and restart), merges with fleet::Merger and publishes each robot's frame as\n"
      "tf2_msgs/TFMessage on /tf (map -> <robot>/odom; rotation and translation of the Sim(3),\n"
      "the scale is in the summary) and the merged map as sensor_msgs/PointCloud2 on /fleet/map.\n"
      "A second live sender of a robot's name is counted, logged once, and ignored.\n"
      "Example:\n"
      "  aploop fleet merge --duration 60 --out merge.json\n"
      "  aploop topic echo /tf --count 1");
  mc->callback([m] { merge(*m); });

  auto r = std::make_shared<ReplayArgs>();
  auto* rc = cmd->add_subcommand(
      "replay",
      "Publish one robot of the synthetic fleet scenario as keyframes (a robot stand-in)");
  rc->add_option("--robot", r->robot, "wheelpi1, wheelpi2 or flypi")->required();
  rc->add_option("--name", r->name, "Publish as this robot name (default: --robot's)");
  rc->add_option("--world", r->world, "office or indoor")->capture_default_str();
  rc->add_option("--seed", r->seed, "Scenario seed (odometry frames, descriptors)")
      ->capture_default_str();
  rc->add_option("--duration", r->duration, "Scenario length [s]")->capture_default_str();
  rc->add_option("--rate", r->rate, "Playback speed factor")->capture_default_str();
  rc->add_option("--from", r->from, "Publish keyframes stamped from here [s] (a restart)")
      ->capture_default_str();
  rc->add_option("--until", r->until, "... and before here [s] (default: to the end)");
  rc->add_option("--session", r->session, "Session id the keyframes carry")->capture_default_str();
  rc->add_option("--wait-matching", r->wait_matching,
                 "Seconds to wait for a subscriber before the first keyframe")
      ->capture_default_str();
  rc->add_option("--truth", r->truth, "Write the robot's true odometry frame here (JSON)");
  rc->add_flag("--distractors", r->distractors, "A similar-looking room on the path");
  rc->add_flag("--overwrite", r->overwrite, "Replace an existing truth file");
  rc->add_flag("--quiet", r->quiet, "No progress output");
  rc->footer(
      "Synthetic keyframes (real scene geometry and visibility, random descriptors), the\n"
      "scenario of bench/fleet_merge: the same --seed gives the same robots in every process.\n"
      "Example:\n"
      "  aploop fleet replay --robot wheelpi2 --world indoor --seed 3 --rate 2 --truth w2.json");
  rc->callback([r] { replay(*r); });

  auto c = std::make_shared<CompareArgs>();
  auto* cc = cmd->add_subcommand("compare", "Score a merge summary against replay's truth files");
  cc->add_option("SUMMARY", c->summary, "Summary of aploop fleet merge --out")->required();
  cc->add_option("TRUTH", c->truths, "Truth files of aploop fleet replay --truth, in start order")
      ->required();
  cc->add_option("--max-rotation-deg", c->max_rotation_deg)->capture_default_str();
  cc->add_option("--max-translation-pct", c->max_translation_pct,
                 "Worst keyframe position error, % of the distance travelled")
      ->capture_default_str();
  cc->add_option("--max-scale-pct", c->max_scale_pct)->capture_default_str();
  cc->add_option("--out,-o", c->out, "Write the errors here (JSON)");
  cc->add_flag("--overwrite", c->overwrite, "Replace an existing output");
  cc->footer(
      "Exit 1 when a robot's latest session is not merged or a merged session is out of bounds.\n"
      "Example: aploop fleet compare merge.json w1.json w2.json flypi.json");
  cc->callback([c, &ctx] { compare(*c, ctx); });

  auto t = std::make_shared<TruthArgs>();
  auto* tc = cmd->add_subcommand(
      "truth", "Write a compare truth file for a robot run: its EVO trajectory aligned to truth");
  tc->add_option("--robot", t->robot, "Robot name, as its keyframes carry it")->required();
  tc->add_option("--gt", t->gt, "True trajectory (TUM, e.g. the run's truth.tum)")->required();
  tc->add_option("--est", t->est, "The trajectory its keyframes' poses are in (TUM)")->required();
  tc->add_option("--out,-o", t->out, "Truth file to write (JSON)")->required();
  tc->add_option("--max-dt", t->max_dt, "Stamp association tolerance [s]")->capture_default_str();
  tc->add_option("--from", t->from, "Only estimate poses stamped from here [s] (one session)");
  tc->add_option("--until", t->until, "... and before here [s]");
  tc->add_flag("--overwrite", t->overwrite, "Replace an existing truth file");
  tc->footer(
      "The Sim(3) alignment of the estimate onto the truth is the robot's odometry frame in\n"
      "the world; EVO's drift is then part of the error fleet compare reports.\n"
      "Example:\n"
      "  aploop fleet truth --robot wheelpi1 --gt out/w1/truth.tum --est out/w1/evo_trajectory.tum "
      "--out w1.json");
  tc->callback([t] { truth(*t); });
}

}  // namespace

APLOOP_COMMAND("fleet", setup_fleet);

}  // namespace aploop::cli::cmd_fleet
