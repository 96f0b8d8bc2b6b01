#pragma once
// What a graph run reports (the `aploop robot run` summary): per node its
// steps, CPU time, deadline misses and latencies; per edge its drops; every
// fault with the node that raised it.

#include <cstddef>
#include <string>
#include <vector>

#include "aploop/robot/edge.hpp"
#include "aploop/robot/fault_plan.hpp"

namespace aploop::robot {

struct NodeStats {
  std::string name, kind;
  std::size_t steps = 0;
  std::size_t deadline_misses = 0;
  double cpu_seconds = 0.0;  ///< Thread CPU time spent in step() (CLOCK_THREAD_CPUTIME_ID).
  double max_step_s = 0.0;   ///< Longest step on the graph clock.
  /// Periodic nodes: how late after its scheduled time a step began, at
  /// most [s, graph clock] (what a missed period is made of: a late wake-up
  /// or a long step).
  double max_wake_late_s = 0.0;
  /// Periodic nodes: steps that began more than half a period late.
  std::size_t late_wakeups = 0;
  /// When the first kMaxMissTimes deadline misses happened [s, graph clock]
  /// (to line them up with the machine's events: a 1 s pattern is the
  /// scheduler's bandwidth period).
  std::vector<double> miss_times;
  static constexpr std::size_t kMaxMissTimes = 64;
  /// now - stamp for every stamp the node recorded (StepContext::record_latency):
  /// sensor time to this node, on the graph clock [s].
  std::vector<double> latencies_s;
  std::vector<double> latency_stamps;  ///< The sensor stamp of each of latencies_s.
};

struct EdgeSummary {
  std::string from, to;  ///< "node.port"
  EdgePolicy policy;
  EdgeStats stats;
};

struct Fault {
  std::string source;  ///< Node name, or "safe-state <action>".
  std::string what;    ///< The exception's message, one line.
  double time = 0.0;   ///< Graph clock [s].
  bool fatal = true;   ///< It stopped the graph (false: handled by the node, counted).
};

struct RunSummary {
  double start_time = 0.0, end_time = 0.0;  ///< Graph clock [s].
  std::vector<NodeStats> nodes;
  std::vector<EdgeSummary> edges;
  std::vector<Fault> faults;
  /// Why the run ended: "duration", "stop requested" or "fault".
  std::string stop_reason;
  /// The run was in lockstep on a simulated clock (RunOptions::lockstep).
  bool lockstep = false;
  /// What `robot run --faults` injected (the graph does not know; the
  /// program that built the robot fills it in for the report).
  FaultPlan injected;
  [[nodiscard]] bool ok() const { return faults.empty(); }
};

}  // namespace aploop::robot
