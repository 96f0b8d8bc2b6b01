#pragma once
// The node graph runtime (issue 12). Nodes are added, ports connected with an
// explicit edge policy, and run() starts one executor thread per node:
// periodic nodes step at their rate on the graph's clock, reactive nodes
// step when an input receives a message. Building the graph refuses a port
// type mismatch, an unknown node or port, a second edge into one input and a
// cycle of edges not marked `feedback`, each with a one-line Error.
//
// Stopping: run() returns when its duration has elapsed on the graph clock,
// when the caller's stop token is triggered (the CLI wires SIGINT to it) or
// when a node throws. A throwing node is a fault: it is recorded with its
// message, the safe-state actions run at once from the faulting thread (motors
// to zero before anything else happens) and the graph stops. Safe-state
// actions run again after every node thread has returned, on every stop, so
// they must be idempotent and thread-safe. Nodes never block without the stop
// token (Clock::sleep_until, Wakeup::wait), so a stop never hangs.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/robot/clock.hpp"
#include "aploop/robot/edge.hpp"
#include "aploop/robot/node.hpp"
#include "aploop/robot/run_summary.hpp"

namespace aploop::robot {

struct RunOptions {
  /// Run length on the graph clock [s]; 0 runs until a stop or a fault.
  double duration_s = 0.0;
  /// Lockstep: the graph's clock must be a SimClock, and run() moves it
  /// itself, to the next periodic step, whenever every node is idle. The run
  /// goes as fast as the machine computes it and its result does not depend
  /// on the machine's speed or load (deadline misses and latencies are then
  /// in simulated time, so they measure nothing). Needs duration_s > 0.
  bool lockstep = false;
  [[nodiscard]] std::string validate(std::string_view owner = "run") const;
};

class Graph {
 public:
  explicit Graph(std::shared_ptr<Clock> clock);
  ~Graph();
  Graph(const Graph&) = delete;
  Graph& operator=(const Graph&) = delete;

  /// Adds a node; throws Error on a duplicate name. Returns the node.
  template <class N>
  N& add(std::unique_ptr<N> node) {
    N& ref = *node;
    add_node(std::move(node));
    return ref;
  }

  /// Connects "node.port" to "node.port"; throws Error naming the edge on an
  /// unknown node or port, a type mismatch, an input already fed, an invalid
  /// policy or a cycle (without policy.feedback).
  void connect(std::string_view from, std::string_view to, EdgePolicy policy);

  /// Registers an action that puts the robot in a safe state (motors to
  /// zero); see the header comment for when it runs.
  void on_safe_state(std::string name, std::function<void()> action);

  /// Runs the graph once (a second call throws Error) and reports.
  RunSummary run(const RunOptions& options, std::stop_token stop = {});

  /// The graph in Graphviz dot: nodes with kind and rate, edges with ports and policy.
  [[nodiscard]] std::string dot() const;

  /// No node is stepping and no reactive node's input has a message waiting (checked twice
  /// around a step counter, so a step that starts in between is seen). With
  /// the periodic nodes asleep on a SimClock, nothing will happen until the
  /// clock moves: the lockstep driver advances only then, so reactive nodes
  /// (estimator, mixer, motors) never lag the simulated time.
  [[nodiscard]] bool idle() const;

  [[nodiscard]] const Clock& clock() const { return *clock_; }
  [[nodiscard]] Node* find(std::string_view name) const;
  [[nodiscard]] std::size_t size() const { return nodes_.size(); }

 private:
  struct Edge;
  struct Executor;
  void add_node(std::unique_ptr<Node> node);
  [[nodiscard]] std::optional<std::vector<std::string>> path(const Node& from,
                                                             const Node& to) const;
  void raise_fault(const std::string& source, const std::string& what);
  void run_safe_state();

  std::shared_ptr<Clock> clock_;
  std::vector<std::unique_ptr<Node>> nodes_;
  std::vector<std::unique_ptr<Edge>> edges_;
  std::vector<std::pair<std::string, std::function<void()>>> safe_actions_;
  std::vector<std::unique_ptr<Executor>> executors_;
  std::mutex fault_mutex_;
  std::vector<Fault> faults_;
  std::stop_source stop_;
  std::atomic<int> stepping_{0};
  std::atomic<std::uint64_t> steps_started_{0};
  /// Held for every step of a lockstep run: one node steps at a time, so a
  /// reactive node never takes a producer's messages while the producer is
  /// still publishing them (whether it took one or both of two IMU samples
  /// published in one step varied from run to run).
  std::mutex lockstep_step_;
  bool lockstep_ = false;
  bool ran_ = false;
};

}  // namespace aploop::robot
