#pragma once
// A node of the robot graph: named ports, a trigger (periodic at a rate, or
// whenever an input receives a message) and a step() that the graph calls on
// the node's own executor thread. A node is a small object with one job
// (a driver, an estimator, a controller); the graph owns the threads.

#include <functional>
#include <memory>
#include <stop_token>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "aploop/robot/clock.hpp"
#include "aploop/robot/port.hpp"

namespace aploop::robot {

struct NodeOptions {
  /// Steps per second on the graph's clock; 0 steps whenever an input has a
  /// message (a reactive node, which must then have an input).
  double rate_hz = 0.0;
  /// Longest allowed step [s, graph clock]; a longer step is a counted
  /// deadline miss (0: no deadline). A periodic node also counts a miss when
  /// it falls a whole period behind.
  double deadline_s = 0.0;
  /// SCHED_FIFO priority of the node's thread in [1, 99] (0: the normal
  /// scheduler). Needs CAP_SYS_NICE (or an rtprio limit); without it the
  /// node runs normally and a warning says so.
  int realtime_priority = 0;
  /// Pin the node's thread to this CPU (-1: any).
  int cpu = -1;
  /// Nice value of the node's thread under the normal scheduler, in [-20,
  /// 19] (0: unchanged; ignored with realtime_priority). It orders the
  /// threads of this process only where the kernel groups processes by
  /// session (autogroup, on here): a renderer at nice -10 got 13 % of a core
  /// on the loaded 2-core VM, so the simulated camera stays SCHED_FIFO.
  /// Lowering it needs CAP_SYS_NICE; without it a warning says so.
  int nice = 0;
  [[nodiscard]] std::string validate(std::string_view owner = "node") const;
};

/// What a step sees: the time base, the graph's stop request (long steps
/// poll it or pass it to Clock::sleep_until) and the node's latency record.
class StepContext {
 public:
  using Reporter = std::function<void(const std::string& what)>;
  StepContext(const Clock& clock, std::stop_token stop, std::vector<double>& latencies,
              Reporter report = {}, std::vector<double>* latency_stamps = nullptr)
      : clock(clock),
        stop(std::move(stop)),
        latencies_(latencies),
        stamps_(latency_stamps),
        report_(std::move(report)) {}
  const Clock& clock;
  std::stop_token stop;
  /// Records now - `stamp`: how old the sensor data is when this node acts on
  /// it (the motor node records the camera exposure stamp it carries).
  void record_latency(double stamp) {
    latencies_.push_back(clock.now() - stamp);
    if (stamps_) stamps_->push_back(stamp);
  }
  /// A fault the node handles itself (a safe reaction is under way): logged
  /// and counted in the run summary, the graph goes on. Throw to stop it.
  void report_fault(const std::string& what) const {
    if (report_) report_(what);
  }

 private:
  std::vector<double>& latencies_;
  std::vector<double>* stamps_;  ///< The stamps of latencies_ (pairs nodes' records).
  Reporter report_;
};

class Node {
 public:
  Node(std::string name, NodeOptions options);
  virtual ~Node() = default;
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] const NodeOptions& options() const { return options_; }
  /// The node's kind for `graph --dot` and summaries ("mpu6050", "pid").
  [[nodiscard]] virtual std::string kind() const { return "node"; }

  /// One unit of work. Exceptions are faults: the graph reports them and
  /// stops safely.
  virtual void step(StepContext& ctx) = 0;

  [[nodiscard]] InputBase* find_input(std::string_view port) const;
  [[nodiscard]] OutputBase* find_output(std::string_view port) const;
  [[nodiscard]] const std::vector<std::unique_ptr<InputBase>>& inputs() const { return inputs_; }
  [[nodiscard]] const std::vector<std::unique_ptr<OutputBase>>& outputs() const { return outputs_; }

 protected:
  /// Declares a port (constructors only; a duplicate name is a bug).
  template <class T>
  Input<T>& add_input(std::string port) {
    check_new_port(port);
    auto p = std::make_unique<Input<T>>(*this, std::move(port));
    Input<T>& ref = *p;
    inputs_.push_back(std::move(p));
    return ref;
  }
  template <class T>
  Output<T>& add_output(std::string port) {
    check_new_port(port);
    auto p = std::make_unique<Output<T>>(*this, std::move(port));
    Output<T>& ref = *p;
    outputs_.push_back(std::move(p));
    return ref;
  }

 private:
  void check_new_port(const std::string& port) const;
  std::string name_;
  NodeOptions options_;
  std::vector<std::unique_ptr<InputBase>> inputs_;
  std::vector<std::unique_ptr<OutputBase>> outputs_;
};

}  // namespace aploop::robot
