#pragma once
// The fleet's node types for robot files, so a robot description can send
// and receive ROS 2 topics (robot knows nothing of the fleet; `aploop robot`
// passes these in robot::BuildOptions::node_types):
//
//   pose_out: {type: ros_publish, message: pose, topic: evo/pose, frame_id: world}
//       input "in" (a pose) -> geometry_msgs/msg/PoseStamped on /<robot>/evo/pose
//   imu_out:  {type: ros_publish, message: imu, topic: imu, qos: sensor_data}
//       input "in" (an IMU reading) -> sensor_msgs/msg/Imu
//   leader:   {type: ros_subscribe, message: pose, topic: /flypi/evo/pose, rate_hz: 50}
//       geometry_msgs/msg/PoseStamped from the topic -> output "out" (a pose)
//   keyframes_out: {type: keyframe_publish, topic: keyframes, min_distance: 0.25}
//       input "frame" (the evo node's output "frame") -> KeyframeProducer ->
//       aploop_msgs/msg/Keyframe on /<robot>/keyframes, reliable (for
//       `aploop fleet merge`); min_rotation_deg and min_parallax_deg too
//
// Relative topics are in the robot's namespace, absolute ones are used as
// they are. Header stamps carry the graph clock's time of the sample; a
// received pose enters the graph stamped with its arrival time.

#include <functional>
#include <map>
#include <string>

#include "aploop/fleet/transport.hpp"
#include "aploop/robot/robot.hpp"

namespace aploop::fleet {

/// Adds ros_publish, ros_subscribe and keyframe_publish to `types`. `transport` is called when
/// the first such node is built (so a robot without them opens no DDS
/// participant) and must outlive the robot's graph.
void add_node_types(std::map<std::string, robot::NodeType>& types,
                    std::function<Transport&()> transport);

}  // namespace aploop::fleet
