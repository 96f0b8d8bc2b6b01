#include "aploop/robot/run_report.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "aploop/core/stats.hpp"
#include "aploop/core/text.hpp"

namespace aploop::robot {
namespace {

double duration(const RunSummary& s) { return std::max(1e-9, s.end_time - s.start_time); }

// A figure that was never measured (no sample) prints as "-", not "nan".
std::string fixed_or_dash(double v, int decimals) {
  return std::isfinite(v) ? format_fixed(v, decimals) : "-";
}

std::string policy_name(const EdgePolicy& p) {
  return p.kind == EdgePolicy::Kind::kLatest ? "latest" : "fifo " + std::to_string(p.capacity);
}

const NodeStats* first_of_kind(const RunSummary& s, std::string_view kind) {
  for (const NodeStats& n : s.nodes)
    if (n.kind == kind && n.latency_stamps.size() == n.latencies_s.size() && !n.latencies_s.empty())
      return &n;
  return nullptr;
}

// The faults reported from `fault`'s time until the next injection's.
std::vector<const Fault*> faults_after(const RunSummary& s, const InjectedFault& fault) {
  double until = std::numeric_limits<double>::infinity();
  for (const InjectedFault& g : s.injected)
    if (g.at_s > fault.at_s) until = std::min(until, g.at_s);
  std::vector<const Fault*> out;
  for (const Fault& f : s.faults)
    if (f.time >= fault.at_s && f.time < until) out.push_back(&f);
  return out;
}

}  // namespace

std::vector<LatencyStage> latency_stages(const RunSummary& s) {
  std::vector<LatencyStage> stages;
  const NodeStats* previous = nullptr;
  for (const std::string_view kind : {"camera", "epf", "evo", "evo_ekf", "motors"}) {
    const NodeStats* n = first_of_kind(s, kind);
    if (!n) continue;
    LatencyStage stage{previous ? previous->name : "exposure", n->name, {}};
    if (!previous) {
      stage.seconds = n->latencies_s;
    } else {
      // A stamp may be recorded more than once (the EKF gets a frame's
      // motion once; a node that saw it twice keeps its first record).
      std::unordered_map<double, double> earlier;
      for (std::size_t i = 0; i < previous->latencies_s.size(); ++i)
        earlier.emplace(previous->latency_stamps[i], previous->latencies_s[i]);
      for (std::size_t i = 0; i < n->latencies_s.size(); ++i)
        if (auto it = earlier.find(n->latency_stamps[i]); it != earlier.end())
          stage.seconds.push_back(n->latencies_s[i] - it->second);
    }
    stages.push_back(std::move(stage));
    previous = n;
  }
  return stages;
}

std::string format_injected_faults(const RunSummary& s) {
  std::string out;
  for (const InjectedFault& f : s.injected) {
    out += "injected: " + describe(f) + " ->";
    const std::vector<const Fault*> then = faults_after(s, f);
    if (then.empty()) out += " nothing reported";
    for (std::size_t i = 0; i < then.size(); ++i)
      out += std::string(i ? "; " : " ") + then[i]->source + " at " +
             fixed_or_dash(then[i]->time, 3) + " s: " + then[i]->what;
    out += "\n";
  }
  return out;
}

std::vector<double> frame_to_motor_latencies(const RunSummary& s) {
  const NodeStats* camera = first_of_kind(s, "camera");
  const NodeStats* motors = first_of_kind(s, "motors");
  std::vector<double> out;
  if (!camera || !motors) return out;
  // The same stamp travels unchanged from the camera to the motors: pair
  // the two records of each frame.
  std::unordered_map<double, double> available;  // exposure -> (available - exposure)
  for (std::size_t i = 0; i < camera->latencies_s.size(); ++i)
    available.emplace(camera->latency_stamps[i], camera->latencies_s[i]);
  for (std::size_t i = 0; i < motors->latencies_s.size(); ++i)
    if (auto it = available.find(motors->latency_stamps[i]); it != available.end())
      out.push_back(motors->latencies_s[i] - it->second);
  return out;
}

std::string format_run_summary(const RunSummary& s) {
  char line[256];
  std::string out =
      "run: " + fixed_or_dash(duration(s), 2) + " s, ended by " + s.stop_reason + "\n";
  if (s.lockstep)
    out +=
        "clock: simulated, in lockstep (misses and latencies are in simulated time, where a "
        "step takes none)\n";
  std::snprintf(line, sizeof line, "%-14s %-10s %8s %8s %8s %7s %9s %9s\n", "node", "kind", "steps",
                "misses", "cpu s", "core %", "lat p50", "lat p99");
  out += line;
  for (const NodeStats& n : s.nodes) {
    const double p50 = percentile(n.latencies_s, 50) * 1e3;
    const double p99 = percentile(n.latencies_s, 99) * 1e3;
    std::snprintf(line, sizeof line, "%-14s %-10s %8zu %8zu %8s %7s %9s %9s\n", n.name.c_str(),
                  n.kind.c_str(), n.steps, n.deadline_misses,
                  fixed_or_dash(n.cpu_seconds, 3).c_str(),
                  fixed_or_dash(100.0 * n.cpu_seconds / duration(s), 1).c_str(),
                  n.latencies_s.empty() ? "-" : (fixed_or_dash(p50, 2) + "ms").c_str(),
                  n.latencies_s.empty() ? "-" : (fixed_or_dash(p99, 2) + "ms").c_str());
    out += line;
  }
  for (const NodeStats& n : s.nodes) {
    if (n.deadline_misses == 0 || n.miss_times.empty()) continue;
    std::vector<std::string> at;
    for (const double t : n.miss_times) at.push_back(fixed_or_dash(t, 3));
    out += n.name + ": misses at " + join(at) +
           (n.deadline_misses > n.miss_times.size() ? ", ..." : "") + " s; longest step " +
           fixed_or_dash(n.max_step_s * 1e3, 2) + " ms, latest wake-up " +
           fixed_or_dash(n.max_wake_late_s * 1e3, 2) + " ms after its time, " +
           std::to_string(n.late_wakeups) + " more than half a period late\n";
  }
  for (const EdgeSummary& e : s.edges)
    if (e.stats.dropped > 0)
      out += "edge " + e.from + " -> " + e.to + " (" + policy_name(e.policy) + "): dropped " +
             std::to_string(e.stats.dropped) + " of " + std::to_string(e.stats.pushed) + "\n";
  if (const std::vector<double> l = frame_to_motor_latencies(s); !l.empty())
    out += "latency frame available -> first motor command: p50 " +
           fixed_or_dash(percentile(l, 50) * 1e3, 2) + " ms, p99 " +
           fixed_or_dash(percentile(l, 99) * 1e3, 2) + " ms (" + std::to_string(l.size()) +
           " frames)\n";
  if (const std::vector<LatencyStage> stages = latency_stages(s); stages.size() > 1) {
    std::string line;
    for (const LatencyStage& st : stages)
      if (!st.seconds.empty())
        line += (line.empty() ? "" : "; ") + st.from + " -> " + st.to + " " +
                fixed_or_dash(percentile(st.seconds, 50) * 1e3, 2) + " / " +
                fixed_or_dash(percentile(st.seconds, 99) * 1e3, 2);
    out += "latency by stage p50 / p99 [ms]: " + line + "\n";
  }
  out += format_fault_count(s);
  out += format_injected_faults(s);
  for (const Fault& f : s.faults)
    out += std::string(f.fatal ? "fault: " : "fault (handled): ") + f.source + " at " +
           fixed_or_dash(f.time, 3) + " s: " + f.what + "\n";
  return out;
}

std::string format_fault_count(const RunSummary& s) {
  const auto fatal =
      std::count_if(s.faults.begin(), s.faults.end(), [](const Fault& f) { return f.fatal; });
  std::string out = "faults: " + std::to_string(s.faults.size()) + " (" +
                    std::to_string(s.faults.size() - static_cast<std::size_t>(fatal)) +
                    " handled, " + std::to_string(fatal) + " fatal)";
  // The first one names the cause (what the safe reaction answered).
  if (!s.faults.empty())
    out += "; first: " + s.faults.front().source + ": " + s.faults.front().what;
  return out + "\n";
}

std::string run_summary_json(const RunSummary& s) {
  nlohmann::ordered_json j;
  j["format"] = "aploop-robot-run 1";
  j["duration_s"] = duration(s);
  j["stop_reason"] = s.stop_reason;
  j["clock"] = s.lockstep ? "lockstep" : "steady";
  auto& nodes = j["nodes"] = nlohmann::ordered_json::array();
  for (const NodeStats& n : s.nodes) {
    nlohmann::ordered_json o;
    o["name"] = n.name;
    o["kind"] = n.kind;
    o["steps"] = n.steps;
    o["deadline_misses"] = n.deadline_misses;
    o["cpu_s"] = n.cpu_seconds;
    o["core_fraction"] = n.cpu_seconds / duration(s);
    o["max_step_s"] = n.max_step_s;
    o["max_wake_late_s"] = n.max_wake_late_s;
    o["late_wakeups"] = n.late_wakeups;
    o["miss_times"] = n.miss_times;
    if (!n.latencies_s.empty()) {
      o["latency_p50_s"] = percentile(n.latencies_s, 50);
      o["latency_p99_s"] = percentile(n.latencies_s, 99);
      o["latency_samples"] = n.latencies_s.size();
    }
    nodes.push_back(o);
  }
  auto& edges = j["edges"] = nlohmann::ordered_json::array();
  for (const EdgeSummary& e : s.edges)
    edges.push_back({{"from", e.from},
                     {"to", e.to},
                     {"policy", policy_name(e.policy)},
                     {"pushed", e.stats.pushed},
                     {"dropped", e.stats.dropped},
                     {"max_depth", e.stats.max_depth}});
  if (const std::vector<double> l = frame_to_motor_latencies(s); !l.empty()) {
    j["frame_to_motor_latency_p50_s"] = percentile(l, 50);
    j["frame_to_motor_latency_p99_s"] = percentile(l, 99);
    j["frame_to_motor_latency_samples"] = l.size();
  }
  auto& stages = j["latency_stages"] = nlohmann::ordered_json::array();
  for (const LatencyStage& st : latency_stages(s)) {
    nlohmann::ordered_json o{{"from", st.from}, {"to", st.to}, {"samples", st.seconds.size()}};
    if (!st.seconds.empty()) {
      o["p50_s"] = percentile(st.seconds, 50);
      o["p99_s"] = percentile(st.seconds, 99);
    }
    stages.push_back(o);
  }
  j["fault_count"] = s.faults.size();
  auto& faults = j["faults"] = nlohmann::ordered_json::array();
  for (const Fault& f : s.faults)
    faults.push_back({{"source", f.source}, {"what", f.what}, {"t", f.time}, {"fatal", f.fatal}});
  auto& injected = j["injected_faults"] = nlohmann::ordered_json::array();
  for (const InjectedFault& f : s.injected) {
    nlohmann::ordered_json o{{"fault", fault_kind_name(f.kind)}, {"t", f.at_s}};
    auto& then = o["then"] = nlohmann::ordered_json::array();
    for (const Fault* g : faults_after(s, f))
      then.push_back({{"source", g->source}, {"what", g->what}, {"t", g->time}});
    injected.push_back(o);
  }
  return j.dump(2) + "\n";
}

}  // namespace aploop::robot
