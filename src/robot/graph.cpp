#include "aploop/robot/graph.hpp"

#include <cxxabi.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <sstream>
#include <thread>

#include "aploop/core/cpu_time.hpp"
#include "aploop/core/error.hpp"
#include "aploop/core/log.hpp"
#include "aploop/core/text.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::robot {
namespace {

// The readable C++ name of a port type for a mismatch message.
std::string type_name(const std::type_info& type) {
  int status = 0;
  std::unique_ptr<char, decltype(&std::free)> name(
      abi::__cxa_demangle(type.name(), nullptr, nullptr, &status), &std::free);
  return status == 0 && name ? std::string(name.get()) : std::string(type.name());
}

// Real-time scheduling and pinning of the calling thread, as the node asks;
// what the system refuses is logged, the node runs anyway.
void apply_scheduling(const Node& node) {
  const NodeOptions& o = node.options();
  if (o.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(o.cpu, &set);
    if (const int err = pthread_setaffinity_np(pthread_self(), sizeof set, &set); err != 0)
      APLOOP_LOG(warn, "robot: " + node.name() + ": cannot pin to CPU " + std::to_string(o.cpu) +
                           ": " + std::strerror(err));
  }
  if (o.realtime_priority > 0) {
    sched_param param{};
    param.sched_priority = o.realtime_priority;
    if (const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param); err != 0)
      APLOOP_LOG(warn, "robot: " + node.name() + ": no SCHED_FIFO priority " +
                           std::to_string(o.realtime_priority) + ": " + std::strerror(err));
  } else if (o.nice != 0) {
    // Linux keeps a nice value per thread (the "process" of setpriority is
    // the thread id here); threads the node starts inherit it.
    if (setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), o.nice) != 0)
      APLOOP_LOG(warn, "robot: " + node.name() + ": cannot set nice " + std::to_string(o.nice) +
                           ": " + std::strerror(errno));
  }
}

// "node.port" -> {node, port}; throws Error naming the edge end.
std::pair<std::string_view, std::string_view> split_endpoint(std::string_view endpoint,
                                                             std::string_view edge) {
  const auto dot = endpoint.find('.');
  require(dot != std::string_view::npos && dot > 0 && dot + 1 < endpoint.size(), [&] {
    return "graph: edge " + std::string(edge) + ": '" + printable(endpoint) +
           "' must be <node>.<port>";
  });
  return {endpoint.substr(0, dot), endpoint.substr(dot + 1)};
}

std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  return s;
}

}  // namespace

EdgePolicy::Kind EdgePolicy::parse_kind(std::string_view name) {
  if (name == "latest") return Kind::kLatest;
  if (name == "fifo") return Kind::kFifo;
  throw Error("edge policy '" + printable(name) + "': must be latest or fifo");
}

std::string EdgePolicy::validate(std::string_view owner) const {
  Validator v(owner);
  v.check(kind == Kind::kLatest || (capacity > 0 && capacity <= (1u << 20)), "capacity", capacity,
          "in [1, 1048576] for a fifo edge");
  return v.message();
}

std::string RunOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.non_negative("duration_s", duration_s);
  v.fail_if(lockstep && !(duration_s > 0), "lockstep needs a duration_s > 0");
  return v.message();
}

struct Graph::Edge {
  Node* from;
  Node* to;
  std::string from_port, to_port;
  EdgeQueueBase* queue;
  [[nodiscard]] std::string from_name() const { return from->name() + "." + from_port; }
  [[nodiscard]] std::string to_name() const { return to->name() + "." + to_port; }
};

struct Graph::Executor {
  Node* node;
  Wakeup wakeup;
  NodeStats stats;
  std::thread thread;
};

Graph::Graph(std::shared_ptr<Clock> clock) : clock_(std::move(clock)) {
  APLOOP_CHECK(clock_ != nullptr);
}

Graph::~Graph() {
  // run() joins its threads before returning; this only guards a graph
  // destroyed while run() unwinds from an exception of our own.
  stop_.request_stop();
  for (auto& e : executors_)
    if (e->thread.joinable()) e->thread.join();
}

void Graph::add_node(std::unique_ptr<Node> node) {
  APLOOP_CHECK(node != nullptr);
  require(!ran_, "graph: cannot add a node after the graph ran");
  require(find(node->name()) == nullptr,
          [&] { return "graph: duplicate node name '" + node->name() + "'"; });
  auto executor = std::make_unique<Executor>();
  executor->node = node.get();
  executor->stats.name = node->name();
  executor->stats.kind = node->kind();
  executors_.push_back(std::move(executor));
  nodes_.push_back(std::move(node));
}

Node* Graph::find(std::string_view name) const {
  for (const auto& n : nodes_)
    if (n->name() == name) return n.get();
  return nullptr;
}

std::optional<std::vector<std::string>> Graph::path(const Node& from, const Node& to) const {
  // Depth-first search over non-feedback edges; returns the node names on
  // the path from `from` to `to` (both included).
  std::vector<const Node*> stack{&from};
  std::vector<const Node*> parent_of(nodes_.size(), nullptr);
  std::vector<bool> seen(nodes_.size(), false);
  auto index = [&](const Node* n) {
    for (std::size_t i = 0; i < nodes_.size(); ++i)
      if (nodes_[i].get() == n) return i;
    APLOOP_CHECK(false, "node not in graph");
    return std::size_t{0};
  };
  seen[index(&from)] = true;
  while (!stack.empty()) {
    const Node* n = stack.back();
    stack.pop_back();
    if (n == &to) {
      std::vector<std::string> names;
      for (const Node* p = n; p != nullptr; p = parent_of[index(p)]) names.push_back(p->name());
      std::reverse(names.begin(), names.end());
      return names;
    }
    for (const auto& e : edges_) {
      if (e->from != n || e->queue->policy().feedback) continue;
      const std::size_t i = index(e->to);
      if (seen[i]) continue;
      seen[i] = true;
      parent_of[i] = n;
      stack.push_back(e->to);
    }
  }
  return std::nullopt;
}

void Graph::connect(std::string_view from, std::string_view to, EdgePolicy policy) {
  const std::string edge = std::string(from) + " -> " + std::string(to);
  require(!ran_, "graph: cannot connect after the graph ran");
  require_valid(policy.validate("graph: edge " + edge));
  // Plain names, not structured bindings: the messages' lambdas capture
  // them, which clang before 16 (the fuzz build's clang 14) rejects.
  const std::pair<std::string_view, std::string_view> from_end = split_endpoint(from, edge);
  const std::pair<std::string_view, std::string_view> to_end = split_endpoint(to, edge);
  const std::string_view from_node = from_end.first, from_port = from_end.second;
  const std::string_view to_node = to_end.first, to_port = to_end.second;
  Node* src = find(from_node);
  Node* dst = find(to_node);
  require(src != nullptr, [&] {
    return "graph: edge " + edge + ": unknown node '" + std::string(from_node) + "'";
  });
  require(dst != nullptr,
          [&] { return "graph: edge " + edge + ": unknown node '" + std::string(to_node) + "'"; });
  OutputBase* out = src->find_output(from_port);
  InputBase* in = dst->find_input(to_port);
  require(out != nullptr, [&] {
    return "graph: edge " + edge + ": node '" + src->name() + "' has no output '" +
           std::string(from_port) + "'";
  });
  require(in != nullptr, [&] {
    return "graph: edge " + edge + ": node '" + dst->name() + "' has no input '" +
           std::string(to_port) + "'";
  });
  require(out->type() == in->type(), [&] {
    return "graph: edge " + edge + ": port type mismatch: output carries " +
           type_name(out->type()) + ", input expects " + type_name(in->type());
  });
  require(!in->connected(),
          [&] { return "graph: edge " + edge + ": input " + std::string(to) + " is already fed"; });
  if (!policy.feedback) {
    if (auto back = path(*dst, *src)) {
      std::string cycle;
      for (const auto& n : *back) cycle += n + " -> ";
      cycle += dst->name();
      throw Error("graph: edge " + edge + " closes the cycle " + cycle +
                  " (mark one edge `feedback` if the loop is intended)");
    }
  }
  Executor* consumer = nullptr;
  for (auto& e : executors_)
    if (e->node == dst) consumer = e.get();
  APLOOP_CHECK(consumer != nullptr);
  EdgeQueueBase& queue = in->attach(policy, consumer->wakeup);
  out->link(queue);
  edges_.push_back(
      std::make_unique<Edge>(Edge{src, dst, std::string(from_port), std::string(to_port), &queue}));
}

void Graph::on_safe_state(std::string name, std::function<void()> action) {
  APLOOP_CHECK(action != nullptr);
  require(!ran_, "graph: cannot add a safe-state action after the graph ran");
  safe_actions_.emplace_back(std::move(name), std::move(action));
}

void Graph::run_safe_state() {
  for (const auto& [name, action] : safe_actions_) {
    try {
      action();
    } catch (const std::exception& e) {
      std::lock_guard lock(fault_mutex_);
      faults_.push_back({"safe-state " + name, one_line(e.what()), clock_->now()});
    }
  }
}

void Graph::raise_fault(const std::string& source, const std::string& what) {
  {
    std::lock_guard lock(fault_mutex_);
    faults_.push_back({source, one_line(what), clock_->now()});
  }
  APLOOP_LOG(error, "robot: fault in " + source + ": " + one_line(what) + "; stopping safely");
  // Safe state first, from this thread: the other nodes may take a while to
  // notice the stop, the motors must not.
  run_safe_state();
  stop_.request_stop();
}

RunSummary Graph::run(const RunOptions& options, std::stop_token stop) {
  require_valid(options.validate());
  require(!ran_, "graph: a graph runs once; build a new one");
  ran_ = true;
  for (const auto& n : nodes_)
    require(n->options().rate_hz > 0 || !n->inputs().empty(), [&] {
      return "graph: node '" + n->name() + "' has neither a rate nor an input, so it never runs";
    });

  const std::stop_token token = stop_.get_token();
  // The caller's stop (SIGINT in the CLI) stops the graph.
  std::stop_callback forward(stop, [this] { stop_.request_stop(); });

  auto* sim_clock = dynamic_cast<SimClock*>(clock_.get());
  require(!options.lockstep || sim_clock != nullptr,
          "graph: lockstep needs a simulated clock (SimClock)");

  RunSummary summary;
  summary.start_time = clock_->now();
  summary.lockstep = options.lockstep;
  lockstep_ = options.lockstep;
  if (lockstep_) sim_clock->set_lockstep(true);

  for (std::size_t index = 0; index < executors_.size(); ++index) {
    Executor* e = executors_[index].get();
    e->thread = std::thread([this, e, token, index] {
      Node& node = *e->node;
      apply_scheduling(node);
      // Nodes due at one instant of a lockstep run step in the order they
      // were added (the robot file's order), the same in every run.
      SimClock::set_thread_order(static_cast<int>(index));
      StepContext ctx(
          *clock_, token, e->stats.latencies_s,
          [this, &node](const std::string& what) {
            APLOOP_LOG(warn, "robot: " + node.name() + ": " + one_line(what));
            std::lock_guard lock(fault_mutex_);
            faults_.push_back({node.name(), one_line(what), clock_->now(), false});
          },
          &e->stats.latency_stamps);
      const double deadline = node.options().deadline_s;
      e->stats.miss_times.reserve(NodeStats::kMaxMissTimes);  // no allocation in the loop
      auto missed = [&] {
        ++e->stats.deadline_misses;
        if (e->stats.miss_times.size() < NodeStats::kMaxMissTimes)
          e->stats.miss_times.push_back(clock_->now());
      };
      // One step, timed on the graph clock (deadlines) and in thread CPU
      // time (the budget per node); false after a fault.
      auto step = [&]() -> bool {
        std::unique_lock<std::mutex> serial;
        if (lockstep_) serial = std::unique_lock(lockstep_step_);
        const double t0 = clock_->now();
        const double cpu0 = thread_cpu_seconds();
        ++stepping_;
        ++steps_started_;
        try {
          node.step(ctx);
        } catch (const std::exception& err) {
          --stepping_;
          raise_fault(node.name(), err.what());
          return false;
        } catch (...) {
          --stepping_;
          raise_fault(node.name(), "an exception that is not a std::exception");
          return false;
        }
        --stepping_;
        const double dt = clock_->now() - t0;
        e->stats.cpu_seconds += thread_cpu_seconds() - cpu0;
        ++e->stats.steps;
        e->stats.max_step_s = std::max(e->stats.max_step_s, dt);
        if (deadline > 0 && dt > deadline) missed();
        return true;
      };
      auto queued = [&] {
        std::size_t n = 0;
        for (const auto& in : node.inputs()) n += in->queued();
        return n;
      };
      if (node.options().rate_hz > 0) {
        const double period = 1.0 / node.options().rate_hz;
        // Absolute times from the period (a relative sleep would add each
        // step's duration and wake-up delay to the next period).
        double next = clock_->now();
        while (clock_->sleep_until(next, token)) {
          const double late = clock_->now() - next;
          e->stats.max_wake_late_s = std::max(e->stats.max_wake_late_s, late);
          if (late > 0.5 * period) ++e->stats.late_wakeups;
          if (!step()) return;
          next += period;
          const double now = clock_->now();
          if (now >= next + period) {
            // A whole period lost: count it once and restart the schedule
            // from now instead of bursting to catch up.
            missed();
            next = now;
          }
        }
      } else {
        // One stop callback for the thread's life, not one per wait (see
        // wakeup.hpp: the stop state's lock).
        std::stop_callback on_stop(token, [e] { e->wakeup.stop(); });
        while (e->wakeup.wait()) {
          // Step while the node consumes what is queued (a node that leaves
          // a message unread is not spun on; the next push wakes it again).
          std::size_t before = queued();
          while (before > 0 && !token.stop_requested()) {
            if (!step()) return;
            const std::size_t after = queued();
            if (after >= before) break;
            before = after;
          }
        }
      }
    });
  }

  // Lockstep: the clock's sleepers are the periodic nodes and this thread
  // (waiting for the end of the run); time moves only while all of them sleep
  // and no reactive node has work (Graph::idle).
  std::jthread driver;
  if (options.lockstep) {
    const auto periodic = static_cast<std::size_t>(std::count_if(
        nodes_.begin(), nodes_.end(), [](const auto& n) { return n->options().rate_hz > 0; }));
    driver = std::jthread([this, sim_clock, sleepers = periodic + 1](std::stop_token done) {
      while (sim_clock->advance_when_idle(sleepers, done, [this] { return idle(); })) {
      }
    });
  }
  if (options.duration_s > 0) {
    clock_->sleep_until(summary.start_time + options.duration_s, token);
  } else {
    std::mutex m;
    std::condition_variable_any cv;
    std::unique_lock lock(m);
    cv.wait(lock, token, [] { return false; });
  }
  {
    std::lock_guard lock(fault_mutex_);
    // Handled faults (fatal = false) do not end a run.
    const bool fatal =
        std::any_of(faults_.begin(), faults_.end(), [](const Fault& f) { return f.fatal; });
    summary.stop_reason = fatal                    ? "fault"
                          : stop.stop_requested()  ? "stop requested"
                          : options.duration_s > 0 ? "duration"
                                                   : "stop requested";
  }
  stop_.request_stop();
  for (auto& e : executors_) e->thread.join();
  if (driver.joinable()) {
    driver.request_stop();
    driver.join();
  }
  run_safe_state();

  summary.end_time = clock_->now();
  for (auto& e : executors_) summary.nodes.push_back(std::move(e->stats));
  for (const auto& e : edges_)
    summary.edges.push_back({e->from_name(), e->to_name(), e->queue->policy(), e->queue->stats()});
  std::lock_guard lock(fault_mutex_);
  summary.faults = faults_;
  return summary;
}

bool Graph::idle() const {
  const std::uint64_t before = steps_started_.load();
  if (stepping_.load() != 0) return false;
  // A periodic node's inputs wait for its next step, which the clock brings.
  for (const auto& n : nodes_)
    if (n->options().rate_hz <= 0)
      for (const auto& in : n->inputs())
        if (in->queued() > 0) return false;
  return steps_started_.load() == before && stepping_.load() == 0;
}

std::string Graph::dot() const {
  auto quoted = [](const std::string& s) { return "\"" + s + "\""; };
  std::ostringstream out;
  out << "digraph robot {\n  rankdir=LR;\n  node [shape=box, fontname=\"Helvetica\"];\n"
      << "  edge [fontname=\"Helvetica\", fontsize=10];\n";
  for (const auto& n : nodes_) {
    std::string label = n->name() + "\\n" + n->kind();
    if (n->options().rate_hz > 0) label += " @ " + format_number(n->options().rate_hz) + " Hz";
    out << "  " << quoted(n->name()) << " [label=" << quoted(label) << "];\n";
  }
  for (const auto& e : edges_) {
    const EdgePolicy& p = e->queue->policy();
    std::string label =
        e->from_port + " -> " + e->to_port + "\\n" +
        (p.kind == EdgePolicy::Kind::kLatest ? std::string("latest")
                                             : "fifo " + std::to_string(p.capacity));
    out << "  " << quoted(e->from->name()) << " -> " << quoted(e->to->name())
        << " [label=" << quoted(label) << (p.feedback ? ", style=dashed" : "") << "];\n";
  }
  out << "}\n";
  return out.str();
}

}  // namespace aploop::robot
