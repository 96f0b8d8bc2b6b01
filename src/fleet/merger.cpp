#include "aploop/fleet/merger.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numbers>
#include <set>

#include "aploop/core/log.hpp"
#include "aploop/core/stats.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::fleet {

std::string MergerOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.nested(place.validate(v.child("place")))
      .nested(match.validate(v.child("match")))
      .nested(ransac.validate(v.child("ransac")))
      .nested(graph.validate(v.child("graph")))
      .positive("max_relative_depth_sigma", max_relative_depth_sigma)
      .at_least("min_point_matches", min_point_matches, 3)
      .positive("agree_rotation_deg", agree_rotation_deg)
      .positive("agree_log_scale", agree_log_scale)
      .positive("agree_distance", agree_distance)
      .non_negative("min_independent_distance", min_independent_distance)
      .at_least("dominance", dominance, 1.0)
      .at_least("merged_verify_every", merged_verify_every, 1)
      .at_least("max_keyframes_per_session", max_keyframes_per_session, 2)
      .at_least("max_path_per_session", max_path_per_session, 2)
      .at_least("max_constraints_per_pair", max_constraints_per_pair, 1)
      .at_least("max_pending_per_session", max_pending_per_session, 2)
      .at_least("solve_every", solve_every, 1);
  return v.message();
}

namespace {

// Records `id` in a session's seen ranges; false if it was there already.
// Ids arrive mostly in order, so a long stream stays a few ranges.
bool insert_id(std::map<std::uint64_t, std::uint64_t>& ranges, std::uint64_t id) {
  auto next = ranges.upper_bound(id);  // the first range starting after id
  if (next != ranges.begin()) {
    const auto prev = std::prev(next);
    if (id <= prev->second) return false;
    if (prev->second + 1 == id) {
      prev->second = id;
      if (next != ranges.end() && next->first == id + 1) {
        prev->second = next->second;
        ranges.erase(next);
      }
      return true;
    }
  }
  if (next != ranges.end() && next->first == id + 1) {
    const std::uint64_t last = next->second;
    ranges.erase(next);
    ranges.emplace(id, last);
    return true;
  }
  ranges.emplace(id, id);
  return true;
}

// The index in `positions` of the older of the two nearest entries (entries
// are in arrival order, so the older is the lower index).
template <class Distance>
std::size_t older_of_nearest(std::size_t n, const Distance& distance) {
  double best = std::numeric_limits<double>::infinity();
  std::size_t victim = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (const double d = distance(i, j); d < best) {
        best = d;
        victim = i;
      }
  return victim;
}

}  // namespace

Merger::Merger(const MergerOptions& options) : options_(options), index_(options.place) {
  require_valid(options.validate());
}

std::size_t Merger::session_index(const Keyframe& kf) {
  const SessionKey key{kf.robot, kf.session};
  if (auto it = session_of_.find(key); it != session_of_.end()) return it->second;
  const std::size_t s = sessions_.size();
  Session session;
  session.frame.key = key;
  session.frame.first_stamp = kf.stamp;
  sessions_.push_back(std::move(session));
  session_of_[key] = s;
  if (s == 0) {
    // The first session heard of defines the common frame; it is fixed in
    // the pose graph, so nothing a later match says can move it.
    Session& ref = sessions_[0];
    ref.node = graph_.add_node(Sim3{}, true);
    ref.frame.merged = true;
    ref.frame.merged_stamp = kf.stamp;
    events_.push_back({key, kf.stamp, true, Sim3{}});
  }
  return s;
}

AddResult Merger::add(const Keyframe& kf) {
  AddResult result;
  ++counters_.keyframes;
  if (std::string problem = kf.validate(); !problem.empty()) {
    ++counters_.invalid;
    // One line per sender, not per sample: a broken robot would flood the log.
    if (logged_robots_.insert(kf.robot).second) APLOOP_LOG(warn, "merger: dropped " + problem);
    result.reason = problem;
    return result;
  }
  const std::size_t s = session_index(kf);
  if (!insert_id(sessions_[s].seen, kf.id)) {
    ++counters_.duplicates;
    result.reason =
        "duplicate keyframe " + sessions_[s].frame.key.str() + "/" + std::to_string(kf.id);
    return result;
  }
  const std::size_t k = store(kf, s);
  Session& session = sessions_[s];
  ++session.frame.keyframes;
  result.used = true;

  const bool verify_now =
      !session.frame.merged ||
      session.frame.keyframes % static_cast<std::size_t>(options_.merged_verify_every) == 0;
  if (verify_now) {
    const auto found = candidates(k, s);
    result.candidates = found.size();
    counters_.candidates += found.size();
    for (const PlaceCandidate& c : found) {
      ++counters_.verifications;
      if (auto constraint = verify(k, c.keyframe)) {
        ++counters_.verified;
        ++result.verified;
        const std::size_t other = constraint->a;
        result.matches.push_back({sessions_[other].frame.key, keyframe(c.keyframe).id,
                                  constraint->T_a_b, constraint->pairs.size()});
        pending_.push_back(std::move(*constraint));
        bound_pending(s);
        bound_pending(other);
      }
    }
  }
  index_.add(k, kf);
  thin(s);
  resolve(result, kf.stamp);
  return result;
}

std::vector<PlaceCandidate> Merger::candidates(std::size_t k, std::size_t s) const {
  // The index ranks keyframes by votes. Taking its best few lets one other
  // session, or robots on the same path that are not merged yet, use up
  // every verification (measured with 8 robots: the last one merged 7.7 s
  // after its first keyframe in sequence time, with an infinitely fast
  // merger). So: one keyframe per session, and sessions whose match tells
  // the most first: a merged and an unmerged side (a hypothesis that can
  // merge a robot), then both merged (refinement), then neither.
  const auto ranked =
      index_.ranked(keyframe(k), [&](std::size_t i) { return slots_[i]->session != s; });
  const bool merged = sessions_[s].frame.merged;
  // Slots left over (fewer sessions than max_candidates) go to the next
  // best keyframes in the same order, so two robots still get three
  // verifications per keyframe (one per session cost the bench's worst
  // merge time: 4.4 -> 6.1 s over 100 indoor runs).
  std::vector<PlaceCandidate> out;
  std::set<std::size_t> sessions_used, chosen;
  for (int round = 0; round < 2; ++round)
    for (int pass = 0; pass < 3; ++pass)
      for (const PlaceCandidate& c : ranked) {
        if (out.size() >= static_cast<std::size_t>(options_.place.max_candidates)) return out;
        const std::size_t other = slots_[c.keyframe]->session;
        const bool other_merged = sessions_[other].frame.merged;
        const int rank = merged != other_merged ? 0 : merged ? 1 : 2;
        if (rank != pass || chosen.count(c.keyframe)) continue;
        if (round == 0 && !sessions_used.insert(other).second) continue;
        chosen.insert(c.keyframe);
        out.push_back(c);
      }
  return out;
}

std::size_t Merger::store(const Keyframe& kf, std::size_t s) {
  std::size_t k = slots_.size();
  if (!free_slots_.empty()) {
    k = free_slots_.back();
    free_slots_.pop_back();
    slots_[k] = Stored{kf, s};
  } else {
    slots_.push_back(Stored{kf, s});
  }
  ++held_;
  Session& session = sessions_[s];
  session.keyframes.push_back(k);
  session.path.emplace_back(kf.stamp, kf.T_odom_body.translation());
  if (session.path.size() > static_cast<std::size_t>(options_.max_path_per_session)) {
    // Every other position: the path keeps its extent at twice the step.
    std::vector<std::pair<double, Eigen::Vector3d>> kept;
    for (std::size_t i = 0; i < session.path.size(); i += 2) kept.push_back(session.path[i]);
    if (kept.back().first != session.path.back().first) kept.push_back(session.path.back());
    session.path = std::move(kept);
  }
  return k;
}

void Merger::thin(std::size_t s) {
  Session& session = sessions_[s];
  while (session.keyframes.size() > static_cast<std::size_t>(options_.max_keyframes_per_session)) {
    std::vector<Eigen::Vector3d> at;
    at.reserve(session.keyframes.size());
    for (std::size_t k : session.keyframes) at.push_back(keyframe(k).T_odom_cam().translation());
    const std::size_t victim = older_of_nearest(
        at.size(), [&](std::size_t i, std::size_t j) { return (at[i] - at[j]).squaredNorm(); });
    const std::size_t k = session.keyframes[victim];
    session.distrusted.erase(keyframe(k).id);
    index_.remove(k, keyframe(k));
    slots_[k].reset();
    free_slots_.push_back(k);
    --held_;
    session.keyframes.erase(session.keyframes.begin() + static_cast<std::ptrdiff_t>(victim));
    ++counters_.evicted;
  }
}

void Merger::bound_pending(std::size_t s) {
  if (sessions_[s].frame.merged) return;  // its constraints are resolved at once
  std::size_t n = 0;
  for (const Constraint& c : pending_) n += c.a == s || c.b == s;
  while (n > static_cast<std::size_t>(options_.max_pending_per_session)) {
    // The oldest waiting match of s (pending_ is in arrival order).
    const auto it = std::find_if(pending_.begin(), pending_.end(),
                                 [&](const Constraint& c) { return c.a == s || c.b == s; });
    pending_.erase(it);
    ++counters_.dropped_pending;
    --n;
  }
}

std::optional<Merger::Constraint> Merger::verify(std::size_t query, std::size_t train) {
  const Keyframe& q = keyframe(query);
  const Keyframe& t = keyframe(train);
  const auto matches = match_features(q, t, options_.match);
  const Eigen::Isometry3d T_q = q.T_odom_cam(), T_t = t.T_odom_cam();
  std::vector<PointPair> pairs;
  const auto usable = [&](const KeyframeFeature& f) {
    return f.has_depth() && f.depth_sigma() * f.rho < options_.max_relative_depth_sigma;
  };
  for (const FeatureMatch& m : matches) {
    const KeyframeFeature& fq = q.features[static_cast<std::size_t>(m.query)];
    const KeyframeFeature& ft = t.features[static_cast<std::size_t>(m.train)];
    if (!usable(fq) || !usable(ft)) continue;
    pairs.push_back(
        {T_t * ft.point_cam(), T_q * fq.point_cam(), ft.depth_sigma(), fq.depth_sigma()});
  }
  APLOOP_LOG(debug, "merger: " + q.robot + "/" + std::to_string(q.id) + " vs " + t.robot + "/" +
                        std::to_string(t.id) + ": " + std::to_string(matches.size()) +
                        " matches, " + std::to_string(pairs.size()) + " with depth");
  if (static_cast<int>(pairs.size()) < options_.min_point_matches) return std::nullopt;
  Sim3RansacOptions ransac = options_.ransac;
  ransac.seed = options_.ransac.seed + static_cast<unsigned>(query * 7919u + train);
  const Sim3RansacResult r = estimate_sim3(pairs, ransac);
  APLOOP_LOG(debug, "merger: sim3 " + r.message + ", " + std::to_string(r.inliers.size()) +
                        " inliers, rms " + std::to_string(r.rms));
  if (!r.success) return std::nullopt;
  Constraint c;
  c.a = slots_[train]->session;
  c.b = slots_[query]->session;
  c.cam_a = T_t.translation();
  c.cam_b = T_q.translation();
  c.id_a = t.id;
  c.id_b = q.id;
  c.T_a_b = r.T_a_b;
  for (int i : r.inliers) c.pairs.push_back(pairs[static_cast<std::size_t>(i)]);
  c.stamp = std::max(q.stamp, t.stamp);
  std::vector<double> da, db;
  for (const PointPair& p : c.pairs) {
    da.push_back((p.a - T_t.translation()).norm());
    db.push_back((p.b - T_q.translation()).norm());
  }
  c.depth_a = median(da);
  c.depth_b = median(db);
  {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const PointPair& p : c.pairs) mean += p.a;
    mean /= static_cast<double>(c.pairs.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const PointPair& p : c.pairs) cov += (p.a - mean) * (p.a - mean).transpose();
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues();
    c.thickness = std::sqrt(std::max(ev(0), 0.0) / ev(2));
    const Eigen::AngleAxisd aa(c.T_a_b.R);
    APLOOP_LOG(debug, "merger: verified " + std::to_string(c.pairs.size()) +
                          " inliers, thickness " + std::to_string(c.thickness) + ", rotation " +
                          std::to_string(aa.angle() * 180 / std::numbers::pi) + " deg");
  }
  return c;
}

bool Merger::agrees(const Sim3& x, const Sim3& y, const std::vector<Eigen::Vector3d>& probe,
                    double scene_depth) const {
  const Sim3Difference d = difference(x, y);
  if (d.rotation_rad * 180.0 / std::numbers::pi > options_.agree_rotation_deg) return false;
  if (d.log_scale > options_.agree_log_scale) return false;
  for (const Eigen::Vector3d& p : probe)
    if ((x * p - y * p).norm() > options_.agree_distance * scene_depth) return false;
  return true;
}

void Merger::accept(const Constraint& c) {
  Session& a = sessions_[c.a];
  Session& b = sessions_[c.b];
  PoseGraphEdge edge{*a.node, *b.node, c.pairs, c.T_a_b.scale};
  // Bounded per pair of sessions: where the two keyframes were, in the
  // common frame, tells which constraints say the same thing twice.
  auto& kept = in_graph_[{std::min(c.a, c.b), std::max(c.a, c.b)}];
  const Sim3& Ta = a.frame.T_common_session;
  const Sim3& Tb = b.frame.T_common_session;
  const Eigen::Vector3d ca = Ta * c.cam_a, cb = Tb * c.cam_b;
  GraphConstraint g{graph_.edges(), c.a < c.b ? ca : cb, c.a < c.b ? cb : ca, c.stamp};
  if (kept.size() < static_cast<std::size_t>(options_.max_constraints_per_pair)) {
    graph_.add_edge(std::move(edge), options_.graph);
    kept.push_back(g);
  } else {
    kept.push_back(g);
    const auto distance = [&](std::size_t i, std::size_t j) {
      return std::max((kept[i].cam_low - kept[j].cam_low).norm(),
                      (kept[i].cam_high - kept[j].cam_high).norm());
    };
    // Never the new one: it is the newest of any pair it is in.
    const std::size_t victim = older_of_nearest(kept.size(), distance);
    g.edge = kept[victim].edge;
    graph_.set_edge(g.edge, std::move(edge), options_.graph);
    kept.erase(kept.begin() + static_cast<std::ptrdiff_t>(victim));
    kept.back() = g;
    ++counters_.replaced_constraints;
  }
  ++a.frame.constraints;
  ++b.frame.constraints;
  ++counters_.accepted;
}

void Merger::distrust(const Constraint& c) {
  // The two keyframes look alike but the common frame puts them at
  // different places, so one of them (the match cannot tell which) saw a
  // look-alike of the other's place. Either one, matched by a robot not
  // merged yet that sees the real place, would give a consistent wrong
  // hypothesis (see MergerOptions::distrust_contradicted).
  if (!options_.distrust_contradicted) return;
  sessions_[c.a].distrusted.insert(c.id_a);
  sessions_[c.b].distrusted.insert(c.id_b);
}

void Merger::merge_session(std::size_t s, const Sim3& T, double stamp, AddResult& result) {
  Session& session = sessions_[s];
  session.node = graph_.add_node(T, false);
  session.frame.merged = true;
  session.frame.T_common_session = T;
  session.frame.merged_stamp = stamp;
  events_.push_back({session.frame.key, stamp, false, T});
  result.merged.push_back(session.frame.key);
  APLOOP_LOG(info,
             "merger: " + session.frame.key.str() + " merged at t = " + std::to_string(stamp));
}

void Merger::resolve(AddResult& result, double stamp) {
  bool changed = true;
  while (changed) {
    changed = false;
    bool accepted_any = false;
    // Constraints between sessions already in the common frame: checked
    // against the current estimate, then into the graph or the bin.
    std::vector<Constraint> keep;
    for (Constraint& c : pending_) {
      const Session& a = sessions_[c.a];
      const Session& b = sessions_[c.b];
      if (!a.frame.merged || !b.frame.merged) {
        keep.push_back(std::move(c));
        continue;
      }
      const Sim3 current = b.frame.T_common_session;
      const Sim3 claimed = a.frame.T_common_session * c.T_a_b;
      const double depth = a.frame.T_common_session.scale * c.depth_a;
      if (agrees(current, claimed, {c.cam_b}, depth)) {
        accept(c);
        ++result.accepted;
        ++unsolved_;
        accepted_any = true;
      } else {
        ++counters_.rejected_inconsistent;
        distrust(c);
      }
    }
    pending_ = std::move(keep);

    // Sessions not yet in the common frame: look for two independent
    // hypotheses that agree.
    struct Hypothesis {
      Sim3 T_common_u;
      Eigen::Vector3d own;           // u's keyframe camera, u's frame
      Eigen::Vector3d other_common;  // the merged side's keyframe camera, common frame
      double stamp;
      double depth;          // scene depth, common units
      std::uint64_t own_id;  // u's keyframe
    };
    std::map<std::size_t, std::vector<Hypothesis>> hypotheses;
    for (const Constraint& c : pending_) {
      const Session& a = sessions_[c.a];
      const Session& b = sessions_[c.b];
      // A merged keyframe that a verified match has contradicted saw a
      // place with a look-alike: what it says about others is not evidence.
      if (a.frame.merged && !b.frame.merged && !a.distrusted.count(c.id_a)) {
        hypotheses[c.b].push_back({a.frame.T_common_session * c.T_a_b, c.cam_b,
                                   a.frame.T_common_session * c.cam_a, c.stamp,
                                   a.frame.T_common_session.scale * c.depth_a, c.id_b});
      } else if (b.frame.merged && !a.frame.merged && !b.distrusted.count(c.id_b)) {
        hypotheses[c.a].push_back({b.frame.T_common_session * c.T_a_b.inverse(), c.cam_a,
                                   b.frame.T_common_session * c.cam_b, c.stamp,
                                   b.frame.T_common_session.scale * c.depth_b, c.id_a});
      }
    }
    counters_.hypotheses = 0;
    for (const auto& [u, hs] : hypotheses) counters_.hypotheses += hs.size();
    for (const auto& [u, hs] : hypotheses) {
      // Which hypotheses agree with which: a cluster is one hypothesis and
      // all that agree with it.
      const std::size_t n = hs.size();
      std::vector<std::vector<char>> agree(n, std::vector<char>(n, 0));
      std::vector<std::size_t> size(n, 0);
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) {
          agree[i][j] = i == j || agrees(hs[i].T_common_u, hs[j].T_common_u, {hs[i].own, hs[j].own},
                                         std::min(hs[i].depth, hs[j].depth));
          size[i] += agree[i][j];
        }
      // A cluster's support: how many of u's keyframes it places (the
      // places on u's path that back it; several matches of one keyframe
      // are one place seen again, see `dominance`).
      std::vector<std::size_t> support(n, 0);
      for (std::size_t i = 0; i < n; ++i) {
        std::vector<std::uint64_t> ids;
        for (std::size_t j = 0; j < n; ++j)
          if (agree[i][j]) ids.push_back(hs[j].own_id);
        std::sort(ids.begin(), ids.end());
        support[i] = static_cast<std::size_t>(std::unique(ids.begin(), ids.end()) - ids.begin());
      }
      // The best supported cluster whose centre disagrees with i's.
      const auto largest_conflicting = [&](std::size_t i) {
        std::size_t largest = 0;
        for (std::size_t k = 0; k < n; ++k)
          if (!agree[i][k]) largest = std::max(largest, support[k]);
        return largest;
      };
      std::optional<std::size_t> best;
      std::size_t best_partner = 0;
      for (std::size_t i = 0; i < n; ++i) {
        // Independent support: another member from a place far enough away
        // on both robots' paths.
        std::optional<std::size_t> partner;
        for (std::size_t j = 0; j < n && !partner; ++j) {
          if (j == i || !agree[i][j]) continue;
          const Hypothesis& x = hs[i];
          const Hypothesis& y = hs[j];
          const double depth = std::min(x.depth, y.depth);
          const double own_apart = (x.T_common_u * x.own - x.T_common_u * y.own).norm();
          const double other_apart = (x.other_common - y.other_common).norm();
          if (own_apart >= options_.min_independent_distance * depth &&
              other_apart >= options_.min_independent_distance * depth)
            partner = j;
        }
        if (!partner) continue;
        // A place that repeats (a symmetric room, a copied one) gives a
        // second, self-consistent cluster: merge only when this cluster
        // has `dominance` times the support of every conflicting one.
        const std::size_t conflicting = largest_conflicting(i);
        if (static_cast<double>(support[i]) < options_.dominance * static_cast<double>(conflicting))
          continue;
        if (!best || support[i] > support[*best] ||
            (support[i] == support[*best] && size[i] > size[*best])) {
          best = i;
          best_partner = *partner;
        }
      }
      if (!best) {
        if (log::enabled(log::Level::debug)) {
          // Why it waits: the largest cluster and the largest one that
          // conflicts with it (how the slow office merges were found).
          std::size_t big = 0;
          for (std::size_t i = 0; i < n; ++i)
            if (support[i] > support[big]) big = i;
          const std::size_t conflicting = largest_conflicting(big);
          double latest = 0;
          for (const Hypothesis& h : hs) latest = std::max(latest, h.stamp);
          APLOOP_LOG(debug, "merger: " + sessions_[u].frame.key.str() +
                                " waits at t = " + std::to_string(latest) + ": " +
                                std::to_string(n) + " hypotheses, best cluster " +
                                std::to_string(size[big]) + " from " +
                                std::to_string(support[big]) + " keyframes, conflicting " +
                                std::to_string(conflicting) + " keyframes");
        }
        continue;
      }
      const Hypothesis& x = hs[*best];
      const Hypothesis& y = hs[best_partner];
      APLOOP_LOG(debug, "merger: " + sessions_[u].frame.key.str() + " cluster of " +
                            std::to_string(size[*best]) + " of " + std::to_string(n) +
                            " hypotheses, from " + std::to_string(support[*best]) + " keyframes");
      // Merged now, by the keyframe being added: its stamp is when the
      // evidence was complete (the two hypotheses' own stamps can be much
      // earlier when the dominance rule made the cluster wait).
      merge_session(u, x.T_common_u, std::max({stamp, x.stamp, y.stamp}), result);
      changed = true;  // its pending constraints are checked in the next pass
    }
    // A session merged by this keyframe is refined as soon as its
    // constraints are in; otherwise solve every solve_every constraints.
    const bool due =
        !result.merged.empty() || unsolved_ >= static_cast<std::size_t>(options_.solve_every);
    if (changed || (accepted_any && due)) {
      unsolved_ = 0;
      if (graph_.edges() > 0) {
        graph_.optimise(options_.graph);
        ++counters_.optimisations;
        for (Session& s : sessions_)
          if (s.node) s.frame.T_common_session = graph_.node(*s.node);
      }
    }
  }
}

std::vector<SessionFrame> Merger::frames() const {
  std::vector<SessionFrame> out;
  out.reserve(sessions_.size());
  for (const Session& s : sessions_) out.push_back(s.frame);
  return out;
}

std::optional<SessionFrame> Merger::frame(const SessionKey& key) const {
  const auto it = session_of_.find(key);
  if (it == session_of_.end()) return std::nullopt;
  return sessions_[it->second].frame;
}

MergedMap Merger::merged_map() const {
  MergedMap out;
  for (const Session& s : sessions_) {
    if (!s.frame.merged) continue;
    const Sim3& T = s.frame.T_common_session;
    std::map<std::int64_t, MapPoint> latest;
    MergedPath path;
    path.key = s.frame.key;
    for (std::size_t k : s.keyframes)
      for (const MapPoint& p : keyframe(k).map_points) latest[p.id] = p;
    for (const auto& [stamp, p] : s.path) path.positions.emplace_back(stamp, T * p);
    std::sort(path.positions.begin(), path.positions.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    for (const auto& [id, p] : latest)
      out.points.push_back({s.frame.key, id, T * p.position, T.scale * p.sigma});
    out.paths.push_back(std::move(path));
  }
  return out;
}

}  // namespace aploop::fleet
