#pragma once
// A robot built from its description: devices opened and probed, nodes
// created by type, connections made. Every problem of the file (unknown
// device or node type, unknown key, a device or calibration that does not
// exist, a port type mismatch, a cycle) is collected with file, line and key,
// and reported together as one Error. Devices that fail their probe are not
// file problems: they are listed in devices() with their error (`robot
// check` prints them; `robot run` refuses to start).

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "aploop/robot/description.hpp"
#include "aploop/robot/device_nodes.hpp"
#include "aploop/robot/device_set.hpp"
#include "aploop/robot/fault_plan.hpp"
#include "aploop/robot/graph.hpp"
#include "aploop/robot/sim_world.hpp"

namespace aploop::robot {

/// What a node type added by another module sees when a robot file names it.
struct NodeTypeContext {
  const std::string& robot;    ///< The description's name (its topics' namespace).
  const std::string& name;     ///< The node's name.
  const NodeOptions& options;  ///< rate_hz, deadline_s, ... (already read).
  Params& params;              ///< Read the rest; report problems here.
  Graph& graph;                ///< Add the node here ...
  bool build;                  ///< ... only when true (false: its options were invalid).
};
/// Builds one node of a type another module defines (the fleet's topic
/// bridges): robot knows nothing of them, the program that links both
/// passes them in BuildOptions::node_types.
using NodeType = std::function<void(NodeTypeContext&)>;

struct BuildOptions {
  std::shared_ptr<Clock> clock;     ///< Required.
  const SimWorld* world = nullptr;  ///< Required by the sim_* devices.
  /// Node types beyond robot's own, by the `type` robot files give them.
  std::map<std::string, NodeType> node_types;
  /// Faults to inject (`robot run --faults`): applied where the imu and
  /// camera nodes read their devices. A fault without such a node in the
  /// robot is an Error naming it.
  FaultPlan faults;
};

class Robot {
 public:
  /// Reads, parses and builds `file`; throws Error listing every problem.
  static std::unique_ptr<Robot> load(const std::filesystem::path& file,
                                     const BuildOptions& options);
  /// As load() but from text (tests).
  static std::unique_ptr<Robot> build(const std::string& text, const std::filesystem::path& file,
                                      const BuildOptions& options);

  [[nodiscard]] const RobotDescription& description() const { return description_; }
  [[nodiscard]] DeviceSet& devices() { return devices_; }
  [[nodiscard]] Graph& graph() { return *graph_; }
  /// The trajectory nodes (their poses go to TUM files after a run).
  [[nodiscard]] const std::vector<const TrajectoryRecorder*>& recorders() const {
    return recorders_;
  }

 private:
  Robot() = default;
  RobotDescription description_;
  DeviceSet devices_;
  std::unique_ptr<Graph> graph_;
  std::vector<const TrajectoryRecorder*> recorders_;
  friend struct RobotBuilder;
};

}  // namespace aploop::robot
