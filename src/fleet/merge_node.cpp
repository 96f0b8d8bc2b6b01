#include "aploop/fleet/merge_node.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "aploop/core/error.hpp"
#include "aploop/core/log.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/fleet/keyframe_msg.hpp"
#include "aploop/fleet/ros2_bag.hpp"
#include "aploop/fleet/ros2_convert.hpp"

namespace aploop::fleet {

std::string MergeNodeOptions::validate(std::string_view owner) const {
  const std::string o(owner);
  if (const std::string m = merger.validate(o + ": merger"); !m.empty()) return m;
  if (frame_id.empty()) return o + ": frame_id is empty";
  if (!(discovery_period_s > 0)) return o + ": discovery_period_s must be > 0";
  if (!(publish_period_s > 0)) return o + ": publish_period_s must be > 0";
  if (!(takeover_silence_s >= 0)) return o + ": takeover_silence_s must be >= 0";
  return "";
}

struct MergeNode::Impl {
  struct Watched {
    MergeNodeRobot status;
    Subscription<msg::Keyframe> sub;
    double owner_heard_s = 0;
    std::set<std::string> logged_duplicates;
  };

  Impl(Transport& t, const MergeNodeOptions& o)
      : transport(t),
        options(o),
        merger(o.merger),
        tf(t.advertise<msg::TFMessage>(o.tf_topic, depth(100))),
        map(t.advertise<msg::PointCloud2>(o.map_topic, depth(1))) {}

  static Qos depth(std::size_t n) {
    Qos q = Qos::defaults();
    q.depth = n;
    return q;
  }

  Transport& transport;
  MergeNodeOptions options;
  Merger merger;
  Publisher<msg::TFMessage> tf;
  Publisher<msg::PointCloud2> map;
  std::map<std::string, Watched> robots;
  std::map<std::pair<std::string, std::string>, std::map<std::uint64_t, std::uint64_t>> numbering;
  std::map<SessionKey, MergeNodeSession> sessions;
  std::map<std::string, std::uint64_t> next_session;
  double next_discovery_s = -1, next_publish_s = -1;
  std::size_t published_tf = 0, published_maps = 0;

  void watch(const std::string& robot) {
    if (robots.count(robot)) return;
    MergeNodeRobot status;
    status.robot = robot;
    robots.emplace(
        robot, Watched{std::move(status),
                       transport.subscribe<msg::Keyframe>(keyframe_topic(robot), keyframe_qos()),
                       0.0,
                       {}});
    APLOOP_LOG(info, "fleet merge: listening to " + keyframe_topic(robot));
  }

  void discover() {
    const std::string type(ros2_type_name<msg::Keyframe>().ros);
    for (const TopicInfo& t : transport.discover(0)) {
      const std::string robot = keyframe_topic_robot(t.name);
      if (!robot.empty() && std::count(t.types.begin(), t.types.end(), type) && t.publishers)
        watch(robot);
    }
  }

  // Whether a keyframe from `sender` may speak for w's robot now.
  bool admit(Watched& w, const std::string& sender, double now_s) {
    MergeNodeRobot& r = w.status;
    if (r.owner.empty() || r.owner == sender) {
      if (r.owner.empty()) r.senders.push_back(sender);
      r.owner = sender;
      w.owner_heard_s = now_s;
      return true;
    }
    const std::vector<std::string> live = w.sub.matched_senders();
    const bool owner_live = std::find(live.begin(), live.end(), r.owner) != live.end();
    if (owner_live && now_s - w.owner_heard_s < options.takeover_silence_s) {
      ++r.duplicate_samples;
      if (w.logged_duplicates.insert(sender).second) {
        r.duplicate_senders.push_back(sender);
        APLOOP_LOG(warn, "fleet merge: " + w.sub.topic() + ": " + sender +
                             " sends keyframes of robot '" + r.robot + "', which " + r.owner +
                             " already sends: a second robot with the same name; its "
                             "keyframes are dropped and counted (logged once)");
      }
      return false;
    }
    APLOOP_LOG(info, "fleet merge: robot '" + r.robot + "' restarted: " + sender +
                         " takes over from " + r.owner + (owner_live ? " (silent)" : " (gone)"));
    ++r.takeovers;
    r.owner = sender;
    r.senders.push_back(sender);
    w.owner_heard_s = now_s;
    return true;
  }

  std::size_t take(double now_s) {
    std::size_t n = 0;
    for (auto& [robot, w] : robots) {
      // Take with senders: the typed take() drops unsound samples first.
      for (auto& [m, sender] : w.sub.take_with_senders()) {
        ++n;
        if (w.status.bytes == 0) w.status.first_s = now_s;
        w.status.last_s = now_s;
        w.status.bytes += cdr_size(m);
        if (m.robot != robot) {
          ++w.status.mismatched;
          continue;
        }
        if (!admit(w, sender, now_s)) continue;
        auto& numbers = numbering[{robot, sender}];
        auto it = numbers.find(m.session);
        if (it == numbers.end()) {
          const std::uint64_t s = ++next_session[robot];
          it = numbers.emplace(m.session, s).first;
          MergeNodeSession ns;
          ns.key = {robot, s};
          ns.sender = sender;
          ns.source_session = m.session;
          ns.first_keyframe_s = now_s;
          sessions[ns.key] = ns;
        }
        Keyframe kf = from_message(m);
        kf.session = it->second;
        ++w.status.keyframes;
        const AddResult r = merger.add(kf);
        for (const SessionKey& k : r.merged)
          if (auto s = sessions.find(k); s != sessions.end() && !s->second.merged_s) {
            s->second.merged_s = now_s;
            APLOOP_LOG(info, "fleet merge: " + k.str() + " merged (" + s->second.sender + ")");
          }
      }
    }
    return n;
  }

  void publish(double) {
    // The latest merged session of each robot is "<robot>/odom".
    std::map<std::string, SessionFrame> latest;
    for (const SessionFrame& f : merger.frames())
      if (f.merged) latest[f.key.robot] = f;  // frames() is in key order: the latest wins
    msg::TFMessage m;
    const msg::Time now = to_ros_time(
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count());
    for (const auto& [robot, f] : latest) {
      msg::TransformStamped t;
      t.header = {now, options.frame_id};
      t.child_frame_id = robot + "/odom";
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = f.T_common_session.R;
      T.translation() = f.T_common_session.t;
      t.transform = to_ros_transform(T);
      m.transforms.push_back(t);
    }
    if (!m.transforms.empty()) {
      tf.publish(m);
      ++published_tf;
    }
    const MergedMap merged = merger.merged_map();
    std::vector<Eigen::Vector3d> points;
    points.reserve(merged.points.size());
    for (const MergedPoint& p : merged.points) points.push_back(p.position);
    if (!points.empty()) {
      map.publish(to_point_cloud2(points, {now, options.frame_id}));
      ++published_maps;
    }
  }
};

MergeNode::MergeNode(Transport& transport, const MergeNodeOptions& options) {
  require_valid(options.validate());
  impl_ = std::make_unique<Impl>(transport, options);
}

MergeNode::~MergeNode() = default;

std::size_t MergeNode::poll(double now_s) {
  Impl& m = *impl_;
  if (now_s >= m.next_discovery_s) {
    m.discover();
    m.next_discovery_s = now_s + m.options.discovery_period_s;
  }
  const std::size_t n = m.take(now_s);
  if (now_s >= m.next_publish_s) {
    m.publish(now_s);
    m.next_publish_s = now_s + m.options.publish_period_s;
  }
  return n;
}

void MergeNode::watch(const std::string& robot) { impl_->watch(robot); }
void MergeNode::publish(double now_s) { impl_->publish(now_s); }
const Merger& MergeNode::merger() const { return impl_->merger; }

std::vector<MergeNodeRobot> MergeNode::robots() const {
  std::vector<MergeNodeRobot> out;
  for (const auto& [name, w] : impl_->robots) out.push_back(w.status);
  return out;
}

std::vector<MergeNodeSession> MergeNode::sessions() const {
  std::vector<MergeNodeSession> out;
  for (const auto& [k, s] : impl_->sessions) out.push_back(s);
  return out;
}

std::size_t MergeNode::dropped_unsound() const {
  std::size_t n = 0;
  for (const auto& [name, w] : impl_->robots) n += w.sub.dropped();
  return n;
}

std::string MergeNode::summary_json(double now_s) const {
  using nlohmann::json;
  const Impl& m = *impl_;
  json j;
  j["elapsed_s"] = now_s;
  j["frame_id"] = m.options.frame_id;
  j["dropped_unsound"] = dropped_unsound();
  std::size_t duplicates = 0, duplicate_senders = 0, takeovers = 0;
  json robots = json::array();
  for (const MergeNodeRobot& r : this->robots()) {
    duplicates += r.duplicate_samples;
    duplicate_senders += r.duplicate_senders.size();
    takeovers += r.takeovers;
    robots.push_back(
        {{"robot", r.robot},
         {"owner", r.owner},
         {"senders", r.senders},
         {"keyframes", r.keyframes},
         {"duplicate_samples", r.duplicate_samples},
         {"duplicate_senders", r.duplicate_senders},
         {"takeovers", r.takeovers},
         {"mismatched", r.mismatched},
         {"keyframe_bytes", r.bytes},
         {"keyframe_bytes_per_s",
          r.last_s > r.first_s ? static_cast<double>(r.bytes) / (r.last_s - r.first_s) : 0.0}});
  }
  j["robots"] = robots;
  j["duplicate_samples"] = duplicates;
  j["duplicate_senders"] = duplicate_senders;
  j["takeovers"] = takeovers;
  const auto& c = m.merger.counters();
  j["merger"] = {{"keyframes", c.keyframes},
                 {"invalid", c.invalid},
                 {"duplicates", c.duplicates},
                 {"verifications", c.verifications},
                 {"verified", c.verified},
                 {"accepted", c.accepted},
                 {"rejected_inconsistent", c.rejected_inconsistent},
                 {"optimisations", c.optimisations}};
  json sessions = json::array();
  const auto& events = m.merger.events();
  for (const SessionFrame& f : m.merger.frames()) {
    json s = {{"robot", f.key.robot},         {"session", f.key.session},
              {"merged", f.merged},           {"keyframes", f.keyframes},
              {"constraints", f.constraints}, {"first_stamp", f.first_stamp}};
    if (auto it = m.sessions.find(f.key); it != m.sessions.end()) {
      s["sender"] = it->second.sender;
      s["source_session"] = it->second.source_session;
      s["first_keyframe_s"] = it->second.first_keyframe_s;
      if (it->second.merged_s) s["merged_s"] = *it->second.merged_s;
    }
    s["reference"] = std::any_of(events.begin(), events.end(), [&](const MergeEvent& e) {
      return e.reference && e.key == f.key;
    });
    if (f.merged) {
      const Eigen::Quaterniond q(f.T_common_session.R);
      s["merged_stamp"] = f.merged_stamp.value_or(NAN);
      s["T_common_session"] = {
          {"rotation_xyzw", {q.x(), q.y(), q.z(), q.w()}},
          {"translation",
           {f.T_common_session.t.x(), f.T_common_session.t.y(), f.T_common_session.t.z()}},
          {"scale", f.T_common_session.scale}};
    }
    sessions.push_back(s);
  }
  j["sessions"] = sessions;
  j["map_points"] = m.merger.merged_map().points.size();
  j["published"] = {{"tf", m.published_tf}, {"map", m.published_maps}};
  return j.dump(2) + "\n";
}

}  // namespace aploop::fleet
