// Merge tests on synthetic keyframes built from the indoor world's geometry
// (synthetic_keyframes.hpp: visibility by ray casting the real scene,
// random descriptors perturbed per view), not on rendered frames: rendering
// and running EVO per robot would take minutes, the suite must stay fast.
#include "aploop/fleet/merger.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>

#include "aploop/core/error.hpp"
#include "aploop/fleet/synthetic_fleet.hpp"
#include "aploop/fleet/synthetic_keyframes.hpp"
#include "aploop/sim/scene_catalog.hpp"

namespace aploop::fleet {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

sim::PathDesign circle(Eigen::Vector2d centre, double radius, double speed, double phase,
                       double height) {
  return [=](double t) {
    const double a = phase + speed * t / radius;
    sim::Waypoint w;
    w.position = Eigen::Vector3d(centre.x() + radius * std::cos(a),
                                 centre.y() + radius * std::sin(a), height);
    w.yaw = a + std::numbers::pi / 2;
    return w;
  };
}

Sim3 frame(double yaw, Eigen::Vector3d t, double scale) {
  // x_world = T_world_odom * x_odom: the odometry frame is rotated, moved
  // and scaled (monocular: 1 odometry unit = `scale` metres).
  Sim3 T;
  T.R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.t = t;
  T.scale = scale;
  return T;
}

struct World {
  sim::SceneSpec spec = sim::make_scene("indoor", sim::Preset::kShort, 1);
  Landmarks landmarks;
  SyntheticCameraOptions camera;
};

World& world() {
  static World w = [] {
    World out;
    std::vector<Eigen::Vector3d> viewpoints;
    for (double x = -3.5; x <= 3.5; x += 0.5)
      for (double y = -2.5; y <= 2.5; y += 0.5) viewpoints.emplace_back(x, y, 1.0);
    out.landmarks = sample_landmarks(out.spec.scene, viewpoints, 60, 6.0, 4);
    out.camera.max_range = 4.0;
    return out;
  }();
  return w;
}

SyntheticRobot robot(const std::string& name, std::uint64_t session, const sim::PathDesign& path,
                     double t0, double t1, const Sim3& T_world_odom) {
  SyntheticRobot r;
  r.robot = name;
  r.session = session;
  r.keyframes = keyframe_poses(path, t0, t1, 0.05, 0.25, 15);
  r.T_world_odom = T_world_odom;
  return r;
}

double travelled(const SyntheticRobot& r) {
  double d = 0;
  for (std::size_t i = 1; i < r.keyframes.size(); ++i)
    d += (r.keyframes[i].second.translation() - r.keyframes[i - 1].second.translation()).norm();
  return d;
}

std::vector<Keyframe> interleave(std::vector<std::vector<Keyframe>> robots) {
  std::vector<Keyframe> all;
  for (auto& r : robots) all.insert(all.end(), r.begin(), r.end());
  std::stable_sort(all.begin(), all.end(),
                   [](const Keyframe& a, const Keyframe& b) { return a.stamp < b.stamp; });
  return all;
}

struct FrameError {
  double rotation_deg, translation_m, scale;
};

// The estimated T_common_session against the truth, with the common frame
// being `reference`'s odometry frame; translation in metres.
FrameError frame_error(const Sim3& estimate, const SyntheticRobot& reference,
                       const SyntheticRobot& robot) {
  const Sim3 truth = reference.T_world_odom.inverse() * robot.T_world_odom;
  const Sim3Difference d = difference(truth, estimate);
  return {d.rotation_rad * kDeg, d.translation * reference.T_world_odom.scale,
          std::exp(d.log_scale) - 1};
}

// Issue 13's goal: merged, within 1 degree, 2 % of the travelled distance
// and 2 % in scale.
void expect_merged_within_goals(const Merger& merger, const SyntheticRobot& reference,
                                const SyntheticRobot& robot) {
  const auto f = merger.frame({robot.robot, robot.session});
  ASSERT_TRUE(f && f->merged) << robot.robot;
  const FrameError e = frame_error(f->T_common_session, reference, robot);
  EXPECT_LT(e.rotation_deg, 1.0);
  EXPECT_LT(e.translation_m, 0.02 * travelled(robot));
  EXPECT_LT(std::abs(e.scale), 0.02);
}

TEST(Merger, TwoRobotsOnAShortSequenceRecoverTheirRelativeFrame) {
  World& w = world();
  const SyntheticRobot a = robot("wheelpi1", 1, circle({-1.2, 0}, 1.0, 0.5, 0, 0.3), 0, 20,
                                 frame(0.3, {-1.0, 0.5, 0.3}, 1.0));
  const SyntheticRobot b = robot("flypi", 1, circle({1.2, 0.3}, 1.0, 0.5, 2.0, 1.2), 2, 20,
                                 frame(-2.1, {1.5, -0.2, 1.2}, 0.45));
  Merger merger;
  for (const Keyframe& kf :
       interleave({synthetic_keyframes(w.spec.scene, w.landmarks, a, w.camera, 1),
                   synthetic_keyframes(w.spec.scene, w.landmarks, b, w.camera, 2)}))
    merger.add(kf);
  expect_merged_within_goals(merger, a, b);
  ASSERT_EQ(merger.events().size(), 2u);
  EXPECT_TRUE(merger.events()[0].reference);
  EXPECT_EQ(merger.events()[1].key.robot, "flypi");
  // The robots see the same room from the start: merged within 5 s.
  EXPECT_LT(merger.events()[1].stamp - 2.0, 5.0);
  // The merged map puts both robots' points where the world has them.
  const MergedMap map = merger.merged_map();
  ASSERT_EQ(map.paths.size(), 2u);
  double worst = 0;
  std::size_t n = 0;
  for (const MergedPoint& p : map.points) {
    const Eigen::Vector3d world_p = a.T_world_odom * p.position;
    worst =
        std::max(worst, (world_p - w.landmarks.positions[static_cast<std::size_t>(p.id)]).norm() /
                            std::max(p.sigma * a.T_world_odom.scale, 1e-3));
    ++n;
  }
  EXPECT_GT(n, 200u);
  EXPECT_LT(worst, 8.0) << "worst merged-point error in sigmas";
}

TEST(Merger, ASimilarLookingRoomDoesNotMergeAWrongFrame) {
  World& w = world();
  const SyntheticRobot a =
      robot("wheelpi1", 1, circle({-1.2, 0}, 1.0, 0.5, 0, 0.3), 0, 20, frame(0.0, {0, 0, 0}, 1.0));
  SyntheticRobot b = robot("wheelpi2", 1, circle({1.2, 0.3}, 1.0, 0.5, 2.0, 0.3), 0, 20,
                           frame(1.0, {0.5, 0.5, 0.3}, 0.7));
  // For its first 1.5 s (0.75 m of path) b is in a room that looks exactly
  // like the place 2.4 m further along -x, rotated by 40 degrees: its views
  // match a's keyframes there in appearance and 3-D structure.
  Eigen::Isometry3d T_seen_true = Eigen::Isometry3d::Identity();
  T_seen_true.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_seen_true.translation() = Eigen::Vector3d(-2.4, 0, 0);
  b.aliases.push_back({0, 1.5, T_seen_true});
  // b's true views begin only after 6 s, as if it drove through a corridor
  // with nothing in common with a.
  const auto b_kfs_all = synthetic_keyframes(w.spec.scene, w.landmarks, b, w.camera, 2);
  std::vector<Keyframe> b_kfs;
  for (const Keyframe& kf : b_kfs_all)
    if (kf.stamp <= 1.5 || kf.stamp >= 6.0) b_kfs.push_back(kf);
  Merger merger;
  for (const Keyframe& kf :
       interleave({synthetic_keyframes(w.spec.scene, w.landmarks, a, w.camera, 1), b_kfs})) {
    merger.add(kf);
    // At no time may b be in the common frame with a wrong transform.
    if (const auto f = merger.frame({"wheelpi2", 1}); f && f->merged) {
      const FrameError e = frame_error(f->T_common_session, a, b);
      ASSERT_LT(e.rotation_deg, 1.0) << "wrong merge at t = " << kf.stamp;
      ASSERT_LT(e.translation_m, 0.1) << "wrong merge at t = " << kf.stamp;
    }
  }
  // The distractor produced verified but wrong matches (the test exercises
  // the consistency check, not just place recognition failing)...
  EXPECT_GT(merger.counters().verified, 0u);
  // ...and b is merged from its true views after 6 s.
  const auto fb = merger.frame({"wheelpi2", 1});
  ASSERT_TRUE(fb && fb->merged);
  EXPECT_GE(*fb->merged_stamp, 6.0);
  EXPECT_GT(merger.counters().rejected_inconsistent, 0u);
}

// A look-alike room that one robot passes once but the others revisit: b
// sees, for its first 1.5 s, what a sees at another place (as in the test
// above), then nothing in common with a until `true_from`. Meanwhile a
// circles past that place again and again, and each of its keyframes there
// matches b's few held look-alike keyframes once more: many hypotheses of
// one wrong frame, from 3-4 of b's keyframes. When b's true views come, the
// true frame has to outweigh the wrong one by the places on b's path that
// back it, not by how often the merged robot saw the look-alike place (the
// bench's slow merges waited for that: a wrong cluster of 13-25 hypotheses
// from 3-5 keyframes).
struct RevisitedLookAlike {
  std::optional<double> merged_stamp;
  std::size_t wrong_hypotheses = 0;  ///< a's verified matches with b before true_from.
  double worst_rotation_deg = 0, worst_translation_m = 0;  ///< While merged.
};

RevisitedLookAlike revisited_look_alike(double true_from, double end) {
  World& w = world();
  const SyntheticRobot a =
      robot("wheelpi1", 1, circle({-1.2, 0}, 1.0, 0.5, 0, 0.3), 0, end, frame(0.0, {0, 0, 0}, 1.0));
  SyntheticRobot b = robot("wheelpi2", 1, circle({1.2, 0.3}, 1.0, 0.5, 2.0, 0.3), 0, end,
                           frame(1.0, {0.5, 0.5, 0.3}, 0.7));
  Eigen::Isometry3d T_seen_true = Eigen::Isometry3d::Identity();
  T_seen_true.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_seen_true.translation() = Eigen::Vector3d(-2.4, 0, 0);
  b.aliases.push_back({0, 1.5, T_seen_true});
  std::vector<Keyframe> b_kfs;
  for (const Keyframe& kf : synthetic_keyframes(w.spec.scene, w.landmarks, b, w.camera, 2))
    if (kf.stamp <= 1.5 || kf.stamp >= true_from) b_kfs.push_back(kf);
  RevisitedLookAlike out;
  Merger merger;
  for (const Keyframe& kf :
       interleave({synthetic_keyframes(w.spec.scene, w.landmarks, a, w.camera, 1), b_kfs})) {
    const AddResult r = merger.add(kf);
    if (kf.robot == "wheelpi1" && kf.stamp < true_from)
      for (const VerifiedMatch& m : r.matches) out.wrong_hypotheses += m.other.robot == "wheelpi2";
    if (const auto f = merger.frame({"wheelpi2", 1}); f && f->merged) {
      const FrameError e = frame_error(f->T_common_session, a, b);
      out.worst_rotation_deg = std::max(out.worst_rotation_deg, e.rotation_deg);
      out.worst_translation_m = std::max(out.worst_translation_m, e.translation_m);
      out.merged_stamp = f->merged_stamp;
    }
  }
  return out;
}

TEST(Merger, ALookAlikePlaceSeenAgainAndAgainDoesNotDelayTheTrueFrame) {
  // a passes the look-alike place for 20 s; b's true views from 20 s on.
  // Counting hypotheses instead of b's keyframes, this waited 19.6 s (39.6 s
  // with the sequence run to 40 s; 11.7 s with true views from 12 s).
  const RevisitedLookAlike r = revisited_look_alike(20.0, 28.0);
  EXPECT_GE(r.wrong_hypotheses, 20u) << "a did not match b's look-alike keyframes again";
  ASSERT_TRUE(r.merged_stamp) << "b never merged";
  EXPECT_GE(*r.merged_stamp, 20.0);
  EXPECT_LT(*r.merged_stamp - 20.0, 5.0) << "issue 13's goal: merged within 5 s of the overlap";
  EXPECT_LT(r.worst_rotation_deg, 1.0);
  EXPECT_LT(r.worst_translation_m, 0.1);
}

TEST(Merger, ALookAlikePlaceSeenAgainAndAgainStillCannotMergeAlone) {
  // The same wrong cluster, grown by a's revisits, with no true views of b
  // at all: b must stay unmerged (one place on b's path places nothing).
  const RevisitedLookAlike r = revisited_look_alike(1e9, 26.0);
  EXPECT_GE(r.wrong_hypotheses, 30u);
  EXPECT_FALSE(r.merged_stamp) << "merged from the look-alike place alone at t = "
                               << r.merged_stamp.value_or(0);
}

// The bench's office run with seed 33 (bench/fleet_merge, 25 s, distractor
// rooms): wheelpi2 is merged before it passes its look-alike of a place on
// wheelpi1's path, so its keyframes there carry wheelpi2's true frame but
// views of wheelpi1's place. The FlyPi, joining at 10 s, sees the real
// place: its matches with those keyframes form a wrong cluster (91 deg,
// 4.6 m off) as large on the FlyPi's side as the true one, and the
// dominance rule waited 6.7 s. wheelpi1's keyframes that match wheelpi2's
// look-alike ones contradict the common frame, which marks both as having
// seen a look-alike place. Returns when the FlyPi merged (sequence time),
// and fails the test on any wrong merge.
std::optional<double> office_seed_33_flypi_merge(bool distrust_contradicted) {
  static const SyntheticWorld office = make_synthetic_world("office");
  const auto robots = synthetic_fleet(office, 33, true, 25.0);
  std::vector<std::vector<Keyframe>> streams;
  for (const SyntheticFleetRobot& r : robots) {
    std::vector<Keyframe> until;  // the first 18 s are enough either way
    for (const Keyframe& kf : r.keyframes)
      if (kf.stamp <= 18.0) until.push_back(kf);
    streams.push_back(std::move(until));
  }
  MergerOptions options;
  options.distrust_contradicted = distrust_contradicted;
  Merger merger(options);
  for (const Keyframe& kf : interleave(streams)) {
    merger.add(kf);
    for (std::size_t i = 1; i < robots.size(); ++i)
      if (const auto f = merger.frame({robots[i].robot.robot, 1}); f && f->merged) {
        const FrameError e = frame_error(f->T_common_session, robots[0].robot, robots[i].robot);
        EXPECT_LT(e.rotation_deg, 1.0) << robots[i].robot.robot << " at t = " << kf.stamp;
      }
  }
  const auto f = merger.frame({"flypi", 1});
  if (!f || !f->merged) return std::nullopt;
  return f->merged_stamp;
}

TEST(Merger, AKeyframeOfALookAlikePlaceOnAMergedRobotDoesNotDelayAThirdRobot) {
  ASSERT_EQ(fleet_plans("office", 25.0).at(2).t0, 10.0) << "the FlyPi's start changed";
  const auto merged = office_seed_33_flypi_merge(true);
  ASSERT_TRUE(merged) << "the FlyPi never merged";
  EXPECT_LT(*merged - 10.0, 5.0) << "issue 13's goal: merged within 5 s of the overlap";
  // The same data with the look-alike keyframes trusted waits longer than
  // the goal, or this test would prove nothing.
  const auto trusted = office_seed_33_flypi_merge(false);
  EXPECT_TRUE(!trusted || *trusted - 10.0 > 5.0) << "merged at t = " << *trusted;
}

// A room whose two halves look alike: for its first 8 s every view of b
// holds, beside its true features, the view from a place rotated by 180
// degrees (a point-symmetric room). Both the true and the symmetric frame
// get independent, self-consistent support; b may be merged only with the
// true one. The same data with the rules off (no independence distance, no
// dominance) must merge the wrong one at some point, or the test would
// prove nothing.
std::optional<double> worst_rotation_while_merged(const MergerOptions& options) {
  World& w = world();
  const SyntheticRobot a =
      robot("wheelpi1", 1, circle({-1.2, 0}, 1.0, 0.5, 0, 0.3), 0, 20, frame(0.0, {0, 0, 0}, 1.0));
  SyntheticRobot b = robot("wheelpi2", 1, circle({1.2, 0.3}, 1.0, 0.5, 2.0, 0.3), 0, 20,
                           frame(1.0, {0.5, 0.5, 0.3}, 0.7));
  Eigen::Isometry3d T_seen_true = Eigen::Isometry3d::Identity();
  T_seen_true.linear() =
      Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  b.aliases.push_back({0, 8.0, T_seen_true, true});
  Merger merger(options);
  std::optional<double> worst;
  for (const Keyframe& kf :
       interleave({synthetic_keyframes(w.spec.scene, w.landmarks, a, w.camera, 1),
                   synthetic_keyframes(w.spec.scene, w.landmarks, b, w.camera, 2)})) {
    merger.add(kf);
    if (const auto f = merger.frame({"wheelpi2", 1}); f && f->merged)
      worst = std::max(worst.value_or(0.0), frame_error(f->T_common_session, a, b).rotation_deg);
  }
  return worst;
}

TEST(Merger, APointSymmetricRoomNeverMergesTheRotatedFrame) {
  // Merged in the end (after 8 s only the true views remain, and their
  // cluster comes to dominate), and never with the rotated frame.
  const auto worst = worst_rotation_while_merged({});
  ASSERT_TRUE(worst);
  EXPECT_LT(*worst, 1.0);
  MergerOptions off;
  off.min_independent_distance = 0;
  off.dominance = 1;
  const auto worst_off = worst_rotation_while_merged(off);
  ASSERT_TRUE(worst_off);
  EXPECT_GT(*worst_off, 90.0) << "the symmetric views did not mislead the rules-off merger";
}

TEST(Merger, ARestartIsANewSessionThatMergesAgainAndTheOldFrameStays) {
  World& w = world();
  const SyntheticRobot a =
      robot("wheelpi1", 1, circle({-1.2, 0}, 1.0, 0.5, 0, 0.3), 0, 20, frame(0.0, {0, 0, 0}, 1.0));
  const auto path_b = circle({1.2, 0.3}, 1.0, 0.5, 2.0, 1.0);
  const SyntheticRobot b1 = robot("flypi", 7, path_b, 0, 9, frame(1.0, {0.5, 0.5, 1}, 0.7));
  // Restarted at 10 s: a new odometry frame (where it was at the restart).
  const SyntheticRobot b2 = robot("flypi", 8, path_b, 10, 20, frame(-0.4, {1.7, 0.9, 1}, 1.3));
  Merger merger;
  std::optional<Sim3> old_frame_before_restart;
  for (const Keyframe& kf :
       interleave({synthetic_keyframes(w.spec.scene, w.landmarks, a, w.camera, 1),
                   synthetic_keyframes(w.spec.scene, w.landmarks, b1, w.camera, 2),
                   synthetic_keyframes(w.spec.scene, w.landmarks, b2, w.camera, 3)})) {
    if (kf.session == 8 && !old_frame_before_restart)
      old_frame_before_restart = merger.frame({"flypi", 7})->T_common_session;
    merger.add(kf);
  }
  const auto f1 = merger.frame({"flypi", 7});
  const auto f2 = merger.frame({"flypi", 8});
  ASSERT_TRUE(f1 && f1->merged);
  ASSERT_TRUE(f2 && f2->merged);
  EXPECT_GE(*f2->merged_stamp, 10.0);
  EXPECT_LT(*f2->merged_stamp, 15.0);
  for (const auto& [f, r] : {std::pair{*f1, b1}, std::pair{*f2, b2}}) {
    const FrameError e = frame_error(f.T_common_session, a, r);
    EXPECT_LT(e.rotation_deg, 1.0) << f.key.str();
    EXPECT_LT(e.translation_m, 0.02 * travelled(r)) << f.key.str();
  }
  // The old session keeps its frame (it left): refinement may move it a
  // little, never far.
  ASSERT_TRUE(old_frame_before_restart);
  const Sim3Difference moved = difference(*old_frame_before_restart, f1->T_common_session);
  EXPECT_LT(moved.rotation_rad * kDeg, 0.5);
  EXPECT_EQ(merger.frames().size(), 3u);
  EXPECT_EQ(merger.events().size(), 3u);
}

TEST(Merger, KeyframesInAnyOrderGiveTheSameRelativeFrame) {
  World& w = world();
  const SyntheticRobot a =
      robot("wheelpi1", 1, circle({-1.2, 0}, 1.0, 0.5, 0, 0.3), 0, 12, frame(0.3, {0, 0, 0}, 1.0));
  const SyntheticRobot b = robot("wheelpi2", 1, circle({1.2, 0.3}, 1.0, 0.5, 2.0, 0.3), 0, 12,
                                 frame(1.0, {0.5, 0.5, 0.3}, 0.7));
  auto all = interleave({synthetic_keyframes(w.spec.scene, w.landmarks, a, w.camera, 1),
                         synthetic_keyframes(w.spec.scene, w.landmarks, b, w.camera, 2)});
  std::reverse(all.begin(), all.end());  // b's last keyframe first: b is the reference
  Merger merger;
  for (const Keyframe& kf : all) merger.add(kf);
  EXPECT_EQ(merger.events().front().key.robot, all.front().robot);
  const auto fa = merger.frame({"wheelpi1", 1});
  const auto fb = merger.frame({"wheelpi2", 1});
  ASSERT_TRUE(fa && fa->merged && fb && fb->merged);
  const Sim3 T_a_b = fa->T_common_session.inverse() * fb->T_common_session;
  const FrameError e = frame_error(T_a_b, a, b);
  EXPECT_LT(e.rotation_deg, 1.0);
  EXPECT_LT(e.translation_m, 0.02 * travelled(b));
}

TEST(Merger, InvalidAndRepeatedKeyframesAreCountedAndDropped) {
  World& w = world();
  const SyntheticRobot a =
      robot("wheelpi1", 1, circle({-1.2, 0}, 1.0, 0.5, 0, 0.3), 0, 2, frame(0, {0, 0, 0}, 1.0));
  auto kfs = synthetic_keyframes(w.spec.scene, w.landmarks, a, w.camera, 1);
  ASSERT_GE(kfs.size(), 2u);
  Merger merger;
  Keyframe nan_pose = kfs[0];
  nan_pose.T_odom_body.translation().x() = std::numeric_limits<double>::quiet_NaN();
  const AddResult r = merger.add(nan_pose);
  EXPECT_FALSE(r.used);
  EXPECT_NE(r.reason.find("T_odom_body"), std::string::npos);
  Keyframe bad_variance = kfs[0];
  bad_variance.features.at(0).rho_variance = -1;
  EXPECT_FALSE(merger.add(bad_variance).used);
  EXPECT_TRUE(merger.add(kfs[0]).used);
  EXPECT_FALSE(merger.add(kfs[0]).used);
  EXPECT_EQ(merger.counters().invalid, 2u);
  EXPECT_EQ(merger.counters().duplicates, 1u);
  EXPECT_EQ(merger.frames().size(), 1u);  // the invalid ones created nothing
}

// The memory bound: on a long stream the keyframes held stay at the cap,
// a robot that joins after the first one has been thinned still merges from
// what is held, and the merged map keeps (nearly) all it had unbounded,
// because the keyframes dropped are the ones nearest another.
TEST(Merger, ALongStreamStaysWithinTheKeyframeBoundAndStillMergesWithTheMapCovered) {
  World& w = world();
  // a laps its circle (12.6 s a lap) almost twice; b joins after a's first lap.
  const SyntheticRobot a =
      robot("wheelpi1", 1, circle({-1.2, 0}, 1.0, 0.5, 0, 0.3), 0, 24, frame(0.3, {0, 0, 0}, 1.0));
  const SyntheticRobot b = robot("flypi", 1, circle({1.2, 0.3}, 1.0, 0.5, 2.0, 1.2), 13, 24,
                                 frame(-2.1, {1.5, -0.2, 1.2}, 0.45));
  const auto all = interleave({synthetic_keyframes(w.spec.scene, w.landmarks, a, w.camera, 1),
                               synthetic_keyframes(w.spec.scene, w.landmarks, b, w.camera, 2)});
  MergerOptions bounded;
  bounded.max_keyframes_per_session = 12;
  bounded.max_path_per_session = 16;
  Merger merger(bounded), unbounded;
  std::size_t held_max = 0, a_received = 0;
  for (const Keyframe& kf : all) {
    merger.add(kf);
    unbounded.add(kf);
    a_received += kf.robot == "wheelpi1";
    held_max = std::max(held_max, merger.stored_keyframes());
  }
  ASSERT_GT(a_received, 3u * 12u) << "the stream is not long enough to test the bound";
  EXPECT_LE(held_max, 2u * 12u);
  EXPECT_EQ(merger.stored_keyframes(), 2u * 12u);
  EXPECT_EQ(merger.counters().evicted, all.size() - 2u * 12u);
  EXPECT_EQ(unbounded.stored_keyframes(), all.size());
  expect_merged_within_goals(merger, a, b);
  // Coverage: the landmarks (map point ids) in the merged map.
  const auto ids = [](const MergedMap& m) {
    std::set<std::pair<std::string, std::int64_t>> out;
    for (const MergedPoint& p : m.points) out.insert({p.key.robot, p.id});
    return out;
  };
  const MergedMap kept = merger.merged_map();
  const auto kept_ids = ids(kept), all_ids = ids(unbounded.merged_map());
  EXPECT_GE(static_cast<double>(kept_ids.size()), 0.8 * static_cast<double>(all_ids.size()))
      << kept_ids.size() << " of " << all_ids.size() << " map points kept";
  // The path is decimated, not cut: it still spans the whole stream.
  std::map<std::string, std::pair<double, double>> span;  // robot: first, last stamp
  for (const Keyframe& kf : all) {
    auto [it, fresh] = span.try_emplace(kf.robot, kf.stamp, kf.stamp);
    it->second.second = kf.stamp;
  }
  ASSERT_EQ(kept.paths.size(), 2u);
  for (const MergedPath& p : kept.paths) {
    ASSERT_FALSE(p.positions.empty());
    EXPECT_LE(p.positions.size(), 16u) << p.key.str();
    EXPECT_EQ(p.positions.front().first, span[p.key.robot].first) << p.key.str();
    EXPECT_EQ(p.positions.back().first, span[p.key.robot].second) << p.key.str();
  }
}

TEST(Merger, OptionsValidateNamesNestedFields) {
  MergerOptions o;
  o.ransac.chi = -1;
  EXPECT_NE(o.validate().find("merger.ransac.chi"), std::string::npos);
  EXPECT_THROW(Merger{o}, Error);
  EXPECT_EQ(MergerOptions{}.validate(), "");
}

}  // namespace
}  // namespace aploop::fleet
