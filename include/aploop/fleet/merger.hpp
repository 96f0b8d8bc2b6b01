#pragma once
// The map merger (issue 13): takes keyframes as they come, in any order and
// from any robot, finds overlaps between robots' maps, estimates each robot
// session's Sim(3) to a common frame (the first session it hears of defines
// it) and keeps the merged map. It is a plain object with no transport and
// no threads, so a merging node can run on any robot or a laptop, and
// several mergers fed the same keyframes agree.
//
// Per keyframe: validate -> place candidates (PlaceIndex) among other
// sessions' keyframes -> descriptor matches with depth -> Sim(3) RANSAC ->
// a verified constraint between two sessions. What a constraint may change:
// - both sessions in the common frame: it must agree with the current
//   estimate (rotation, scale, and where it puts the keyframe) or it is
//   rejected and counted; accepted ones join the pose graph (Ceres);
// - one session not yet in the common frame: it is a hypothesis for that
//   session's frame. A session is first accepted only when two verified
//   matches from places at least min_independent_distance apart (on both
//   robots' paths) agree on the same frame, and that cluster of agreeing
//   hypotheses covers more of the robot's keyframes than any conflicting
//   cluster (dominance): one similar-looking place cannot place a robot,
//   and a room that looks alike as a whole (symmetric walls) blocks the
//   merge until the evidence is lopsided. The two keyframes of a match
//   that contradicts the common frame (both sessions merged) saw a place
//   with a look-alike; they give no hypotheses for other sessions.
// Robots joining late are merged when they first overlap; a robot that
// leaves keeps its frame and map; a restart (new session id) is a new
// unknown, merged again like a new robot (its earlier sessions' keyframes
// are candidates too).
// Memory is bounded per session (max_keyframes_per_session and the other
// max_* options): over the cap, the older of the two nearest held keyframes
// goes, so a long stream keeps the map's coverage at a bounded size.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/fleet/keyframe.hpp"
#include "aploop/fleet/place_recognition.hpp"
#include "aploop/fleet/pose_graph.hpp"
#include "aploop/fleet/sim3.hpp"
#include "aploop/fleet/sim3_ransac.hpp"

namespace aploop::fleet {

struct MergerOptions {
  PlaceIndexOptions place;
  MatchOptions match;
  Sim3RansacOptions ransac;
  PoseGraphOptions graph;
  /// Features whose depth sigma / depth exceeds this carry no 3-D point for
  /// the verification (a poorly triangulated depth would only add noise).
  double max_relative_depth_sigma = 0.25;
  int min_point_matches = 20;  ///< Descriptor matches with depth needed to try RANSAC.
  /// Agreement of two estimates of a session's frame (two hypotheses, or a
  /// new constraint against the current estimate): rotation [deg], |log
  /// scale|, and the distance between where the two put the keyframe
  /// cameras involved, as a fraction of the scene depth (the median distance
  /// of the matched points from the camera). Distances are relative to the
  /// scene because a monocular robot's units are arbitrary.
  double agree_rotation_deg = 3.0;
  double agree_log_scale = 0.05;
  double agree_distance = 0.1;
  /// Two hypotheses count as independent only when their keyframes are this
  /// far apart on both robots' paths, as a multiple of the scene depth.
  double min_independent_distance = 0.5;
  /// A session's frame is accepted only when the agreeing cluster has at
  /// least this many times the support of any conflicting cluster (a
  /// symmetric or repeated room gives a consistent wrong cluster). Support
  /// is the number of distinct keyframes of the unmerged session among the
  /// cluster's hypotheses, not the number of hypotheses: every merged
  /// keyframe that later sees a look-alike place matches the same few held
  /// keyframes of the robot that passed it again, which adds hypotheses but
  /// no new place on that robot's path (measured: the wrong clusters that
  /// delayed the bench's slow merges had 13-25 hypotheses from 3-5 keyframes).
  double dominance = 1.5;
  /// The keyframes of a verified match between two merged sessions that
  /// contradicts their frames saw a look-alike place (one of the two, the
  /// match cannot tell which): they give no hypotheses for sessions not yet
  /// merged. Without it, a robot merged before it passed a look-alike room
  /// lends that room its own frame, and a third robot that sees the real
  /// place gets a consistent wrong cluster as large as the true one
  /// (measured: the office FlyPi's merges over 5 s in the bench).
  bool distrust_contradicted = true;
  /// Once a session is merged, verify its keyframes against others only
  /// every this many keyframes (the constraints keep the graph up to date;
  /// verifying every keyframe costs time and adds little).
  int merged_verify_every = 3;
  /// Memory bound per robot session: keyframes held for place recognition
  /// and the merged map. Beyond it the merger drops the older of the two
  /// held keyframes of that session whose cameras are nearest each other,
  /// so what is held stays spread over everything the robot has covered
  /// (a robot that comes back to a place replaces its old keyframe there).
  int max_keyframes_per_session = 150;
  /// Path positions kept per session for the merged map; beyond it every
  /// other one is dropped (the path keeps its extent, at a coarser step).
  int max_path_per_session = 2000;
  /// Pose-graph constraints kept per pair of sessions; beyond it a new one
  /// replaces the older of the two nearest (by where their keyframes are),
  /// so the graph stays bounded and spread over the overlap.
  int max_constraints_per_pair = 8;
  /// Verified matches kept waiting per session not yet merged (the oldest
  /// go first): a robot that never merges must not grow without bound.
  int max_pending_per_session = 256;
  /// Pose-graph solves: at once when a session merges, otherwise after this
  /// many accepted constraints (each solve is over every constraint; the
  /// estimate the next constraints are checked against moves little).
  int solve_every = 4;
  [[nodiscard]] std::string validate(std::string_view owner = "merger") const;
};

/// One session's frame in the common frame.
struct SessionFrame {
  SessionKey key;
  bool merged = false;
  Sim3 T_common_session;  ///< Valid when merged.
  double first_stamp = 0;
  std::optional<double> merged_stamp;  ///< Stamp of the keyframe that merged it.
  std::size_t keyframes = 0;
  std::size_t constraints = 0;  ///< Accepted constraints touching the session.
};

struct MergeEvent {
  SessionKey key;
  double stamp = 0;        ///< Sequence time of the keyframe that completed the merge.
  bool reference = false;  ///< The session that defines the common frame.
  Sim3 T_common_session;   ///< At the time of the merge.
};

struct MergerCounters {
  std::size_t keyframes = 0;                    ///< Received.
  std::size_t invalid = 0;                      ///< Dropped: Keyframe::validate failed.
  std::size_t duplicates = 0;                   ///< Dropped: (robot, session, id) seen before.
  std::size_t candidates = 0;                   ///< Place candidates returned by the index.
  std::size_t verifications = 0, verified = 0;  ///< Sim(3) RANSAC runs, and successes.
  std::size_t hypotheses = 0;             ///< Currently pending hypotheses for unmerged sessions.
  std::size_t accepted = 0;               ///< Constraints in the pose graph.
  std::size_t rejected_inconsistent = 0;  ///< Verified but contradicting the estimate.
  std::size_t optimisations = 0;          ///< Pose-graph solves.
  std::size_t evicted = 0;                ///< Keyframes dropped by the memory bound.
  std::size_t replaced_constraints = 0;   ///< Graph constraints replaced by the bound.
  std::size_t dropped_pending = 0;        ///< Waiting matches dropped by the bound.
};

/// One verified match of add()'s keyframe against a held keyframe of
/// another session (what the merger then does with it is in the counters).
struct VerifiedMatch {
  SessionKey other;            ///< The matched keyframe's session.
  std::uint64_t other_id = 0;  ///< The matched keyframe's id.
  Sim3 T_other_this;           ///< Maps the keyframe's session frame into the other's.
  std::size_t inliers = 0;
};

/// What add() did with one keyframe.
struct AddResult {
  bool used = false;
  std::string reason;  ///< Why not used ("" when used).
  std::size_t candidates = 0, verified = 0, accepted = 0;
  std::vector<VerifiedMatch> matches;  ///< The `verified` matches, for diagnostics.
  std::vector<SessionKey> merged;      ///< Sessions merged by this keyframe.
};

struct MergedPoint {
  SessionKey key;
  std::int64_t id = -1;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< Common frame.
  double sigma = 0;                                    ///< Common units.
};

struct MergedPath {
  SessionKey key;
  std::vector<std::pair<double, Eigen::Vector3d>> positions;  ///< (stamp, body position, common).
};

struct MergedMap {
  std::vector<MergedPoint> points;
  std::vector<MergedPath> paths;
};

class Merger {
 public:
  explicit Merger(const MergerOptions& options = {});

  /// Takes one keyframe. An invalid keyframe (Keyframe::validate) or a
  /// repeated (robot, session, id) is counted and dropped, never thrown.
  AddResult add(const Keyframe& keyframe);

  [[nodiscard]] std::vector<SessionFrame> frames() const;
  [[nodiscard]] std::optional<SessionFrame> frame(const SessionKey& key) const;
  [[nodiscard]] const std::vector<MergeEvent>& events() const { return events_; }
  [[nodiscard]] const MergerCounters& counters() const { return counters_; }
  /// Keyframes held in memory now (bounded: max_keyframes_per_session).
  [[nodiscard]] std::size_t stored_keyframes() const { return held_; }
  /// Every merged session's map points (the latest observation of each id)
  /// and keyframe path, in the common frame.
  [[nodiscard]] MergedMap merged_map() const;

 private:
  struct Constraint {
    std::size_t a = 0, b = 0;  ///< Session indices; T_a_b maps b's frame into a's.
    /// The two keyframes' camera positions, each in its session's frame (the
    /// keyframes themselves may be dropped by the memory bound meanwhile).
    Eigen::Vector3d cam_a = Eigen::Vector3d::Zero(), cam_b = Eigen::Vector3d::Zero();
    std::uint64_t id_a = 0, id_b = 0;  ///< The two keyframes' ids.
    Sim3 T_a_b;
    std::vector<PointPair> pairs;
    double stamp = 0;
    double depth_a = 0, depth_b = 0;  ///< Median distance of the inliers from each camera.
    double thickness = 0;  ///< sqrt(smallest / largest eigenvalue) of the inliers' spread.
  };
  struct Stored {
    Keyframe keyframe;
    std::size_t session = 0;
  };
  /// A constraint in the pose graph, for the per-pair bound.
  struct GraphConstraint {
    std::size_t edge = 0;  ///< PoseGraph edge index.
    /// The keyframes' cameras in the common frame: of the session with the
    /// lower index, and of the other.
    Eigen::Vector3d cam_low, cam_high;
    double stamp = 0;
  };
  struct Session {
    SessionFrame frame;
    std::optional<std::size_t> node;                       ///< Pose-graph node when merged.
    std::vector<std::size_t> keyframes;                    ///< Held slots, in arrival order.
    std::vector<std::pair<double, Eigen::Vector3d>> path;  ///< (stamp, body position), odometry.
    std::map<std::uint64_t, std::uint64_t> seen;  ///< Keyframe ids seen, as [first, last] ranges.
    /// Held keyframes in a verified match that contradicted the common
    /// frame (see distrust()); they place no other session.
    std::set<std::uint64_t> distrusted;
  };

  std::size_t session_index(const Keyframe& kf);
  /// Place candidates for slot k of session s: at most place.max_candidates,
  /// first one keyframe per other session, the most informative first.
  [[nodiscard]] std::vector<PlaceCandidate> candidates(std::size_t k, std::size_t s) const;
  std::optional<Constraint> verify(std::size_t query, std::size_t train);
  [[nodiscard]] bool agrees(const Sim3& x, const Sim3& y, const std::vector<Eigen::Vector3d>& probe,
                            double scene_depth) const;
  [[nodiscard]] const Keyframe& keyframe(std::size_t slot) const { return slots_[slot]->keyframe; }
  std::size_t store(const Keyframe& kf, std::size_t session);
  /// The memory bound: drops keyframes of session `s` beyond the cap.
  void thin(std::size_t s);
  void bound_pending(std::size_t s);
  void accept(const Constraint& c);
  /// Marks both keyframes of a match rejected as inconsistent.
  void distrust(const Constraint& c);
  void merge_session(std::size_t s, const Sim3& T, double stamp, AddResult& result);
  /// Moves pending constraints into the graph or the bin until nothing
  /// changes; `stamp` is the keyframe being added (a merge's time).
  void resolve(AddResult& result, double stamp);

  MergerOptions options_;
  PlaceIndex index_;
  std::vector<std::optional<Stored>> slots_;  ///< Keyframes held; freed slots are reused.
  std::vector<std::size_t> free_slots_;
  std::size_t held_ = 0;
  std::vector<Session> sessions_;
  std::map<SessionKey, std::size_t> session_of_;
  std::vector<Constraint> pending_;
  PoseGraph graph_;
  std::map<std::pair<std::size_t, std::size_t>, std::vector<GraphConstraint>> in_graph_;
  std::size_t unsolved_ = 0;  ///< Constraints accepted since the last solve.
  std::vector<MergeEvent> events_;
  MergerCounters counters_;
  std::set<std::string> logged_robots_;  ///< Senders of invalid keyframes already logged.
};

}  // namespace aploop::fleet
