#pragma once
// The merging node (issue 13) as a process of its own: it finds every
// robot's keyframe topic on the transport ("/<robot>/keyframes",
// aploop_msgs/msg/Keyframe) by discovery, feeds what arrives to a Merger,
// and publishes each robot's frame as tf2_msgs/TFMessage on /tf (parent
// `frame_id`, child "<robot>/odom") and the merged map as
// sensor_msgs/PointCloud2. `aploop fleet merge` runs one; any robot or a
// laptop can, since the merger needs nothing but the keyframes.
//
// Who may speak for a robot name: the first sender heard on its topic owns
// it. Another sender's keyframes are a second live robot with the same name
// while the owner is still matched and was heard within
// takeover_silence_s: they are dropped and counted, logged once per sender.
// Otherwise the new sender takes the name over: the robot restarted (new
// process, new DDS GUID, keyframe ids from 0 again). Sessions are numbered
// here per (sender, the robot's session id), so a restart that reuses its
// session id is still a new session for the merger.
// TF carries no scale: the transform is the rotation and translation of the
// Sim(3) x_common = s R x_odom + t; the scale is in the summary, and the
// merged map's points are in the common frame.

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/fleet/merger.hpp"
#include "aploop/fleet/transport.hpp"

namespace aploop::fleet {

struct MergeNodeOptions {
  MergerOptions merger;
  std::string frame_id = "map";  ///< The common frame's TF name.
  std::string tf_topic = "/tf";  ///< ROS 2's TF topic.
  std::string map_topic = "/fleet/map";
  double discovery_period_s = 1.0;  ///< How often to look for new robots.
  double publish_period_s = 1.0;    ///< How often to publish /tf and the map.
  double takeover_silence_s = 3.0;  ///< Owner silent this long: another sender may take over.
  [[nodiscard]] std::string validate(std::string_view owner = "merge node") const;
};

/// One robot name as the node sees it.
struct MergeNodeRobot {
  std::string robot;
  std::string owner;                  ///< The sender whose keyframes are used now.
  std::vector<std::string> senders;   ///< Every sender that owned the name, in order.
  std::size_t keyframes = 0;          ///< Used.
  std::size_t duplicate_samples = 0;  ///< Dropped: from a second live sender.
  std::vector<std::string> duplicate_senders;
  std::size_t takeovers = 0;       ///< Restarts: another sender took the name over.
  std::size_t mismatched = 0;      ///< Dropped: the keyframe names another robot.
  std::size_t bytes = 0;           ///< CDR payload of every keyframe sample taken (cdr_size).
  double first_s = 0, last_s = 0;  ///< Node time of the first and last sample taken.
};

/// A merger session: one (sender, session id) of one robot.
struct MergeNodeSession {
  SessionKey key;  ///< As given to the Merger (session numbered here, from 1).
  std::string sender;
  std::uint64_t source_session = 0;  ///< The robot's own session id.
  double first_keyframe_s = 0;       ///< Node time of its first keyframe.
  std::optional<double> merged_s;    ///< Node time when it was merged.
};

class MergeNode {
 public:
  /// `transport` must outlive the node.
  explicit MergeNode(Transport& transport, const MergeNodeOptions& options = {});
  ~MergeNode();
  MergeNode(const MergeNode&) = delete;
  MergeNode& operator=(const MergeNode&) = delete;

  /// At node time `now_s` (seconds, monotonic): looks for new robots when
  /// due, merges every keyframe that arrived, publishes when due. Returns
  /// the number of keyframes taken.
  std::size_t poll(double now_s);
  /// Subscribes to `robot`'s keyframes now (discovery does this by itself).
  void watch(const std::string& robot);
  /// Publishes /tf and the map now.
  void publish(double now_s);

  [[nodiscard]] const Merger& merger() const;
  [[nodiscard]] std::vector<MergeNodeRobot> robots() const;
  [[nodiscard]] std::vector<MergeNodeSession> sessions() const;
  [[nodiscard]] std::size_t dropped_unsound() const;
  /// Everything above as JSON (the summary `aploop fleet merge` writes).
  [[nodiscard]] std::string summary_json(double now_s) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aploop::fleet
