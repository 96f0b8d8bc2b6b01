#pragma once
// What a graph run reports (the `aploop robot run` summary): per node its
// steps, CPU time, deadline misses and latencies; per edge its drops; every
// fault with the node that raised it.

#include <cstddef>
#include <string>
#include <vector>

#include "aploop/robot/edge.hpp"

namespace aploop::robot {

struct NodeStats {
  std::string name, kind;
  std::size_t steps = 0;
  std::size_t deadline_misses = 0;
  double cpu_seconds = 0.0;  ///< Thread CPU time spent in step() (CLOCK_THREAD_CPUTIME_ID).
  double max_step_s = 0.0;   ///< Longest step on the graph clock.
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
  [[nodiscard]] bool ok() const { return faults.empty(); }
};

}  // namespace aploop::robot
