// One-way latency of the fleet transport as half the round trip of a
// ping-pong: the ping side publishes on /aploop_bench/ping and waits for the
// pong side to send the same message back on /aploop_bench/pong before the
// next one (no queueing, so this is latency, not throughput). Reliable
// `default` QoS. Paths: the in-process bus (a pong thread), DDS between two
// participants of one process (a pong thread), DDS between two processes
// (this program started again with --role pong); --role ping / pong run one
// side, for the network-namespace script bench/fleet_netns_latency.sh.

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "aploop/fleet/dds_transport.hpp"
#include "aploop/fleet/transport.hpp"
#include "bench_cli.hpp"

extern char** environ;

namespace {

namespace fleet = aploop::fleet;
using Clock = std::chrono::steady_clock;

const char* kPing = "/aploop_bench/ping";
const char* kPong = "/aploop_bench/pong";

struct Args {
  std::string role = "all", payload = "pose";
  int domain = 0, count = 2000, warmup = 100;
};

fleet::msg::Image image_sample() {
  fleet::msg::Image m;
  m.height = 240;
  m.width = 320;
  m.encoding = "mono8";
  m.step = 320;
  m.data.assign(320 * 240, 0x7f);
  return m;
}

template <class T>
T sample() {
  if constexpr (std::is_same_v<T, fleet::msg::Image>) {
    return image_sample();
  } else {
    T m;
    m.header.frame_id = "map";
    return m;
  }
}

// Sends back every ping until `stop` or, with `until_unmatched`, until the
// ping side has gone after having been there.
template <class T>
void pong(fleet::Transport& t, const std::atomic<bool>& stop, bool until_unmatched) {
  auto sub = t.subscribe<T>(kPing);
  auto pub = t.advertise<T>(kPong);
  bool seen = false;
  const auto start = Clock::now();
  while (!stop) {
    if (sub.wait(0.1))
      for (const T& m : sub.take()) pub.publish(m);
    const bool matched = sub.matched() > 0;
    seen = seen || matched;
    if (until_unmatched && seen && !matched) break;
    if (until_unmatched && !seen && Clock::now() - start > std::chrono::seconds(30)) break;
  }
}

// Round trips [s] of `count` pings after `warmup` unrecorded ones.
template <class T>
std::vector<double> ping(fleet::Transport& t, const Args& a) {
  auto pub = t.advertise<T>(kPing);
  auto sub = t.subscribe<T>(kPong);
  if (!pub.wait_for_matched(1, 30) || !sub.wait_for_matched(1, 30)) {
    std::fprintf(stderr, "fleet_transport: no pong side within 30 s\n");
    return {};
  }
  T m = sample<T>();
  std::vector<double> rtt;
  for (int i = 0; i < a.warmup + a.count; ++i) {
    m.header.stamp.sec = i;
    const auto t0 = Clock::now();
    pub.publish(m);
    bool back = false;
    while (!back) {
      if (!sub.wait(2.0)) {
        std::fprintf(stderr, "fleet_transport: ping %d lost\n", i);
        return {};
      }
      for (const T& r : sub.take()) back = back || r.header.stamp.sec == i;
    }
    if (i >= a.warmup) rtt.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return rtt;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

void report(const std::string& path, const std::string& payload, const std::vector<double>& rtt) {
  if (rtt.empty()) {
    std::printf("| %s | %s | failed | | |\n", path.c_str(), payload.c_str());
    return;
  }
  std::printf("| %s | %s | %.1f | %.1f | %.1f |\n", path.c_str(), payload.c_str(),
              0.5e6 * quantile(rtt, 0.5), 0.5e6 * quantile(rtt, 0.99),
              0.5e6 * *std::max_element(rtt.begin(), rtt.end()));
  std::fflush(stdout);
}

std::unique_ptr<fleet::Transport> dds(int domain) {
  fleet::DdsOptions o;
  o.domain = domain;
  return fleet::make_dds_transport(o);
}

template <class T>
std::vector<double> with_pong_thread(fleet::Transport& a, fleet::Transport& b, const Args& args) {
  std::atomic<bool> stop{false};
  std::thread p([&] { pong<T>(b, stop, false); });
  std::vector<double> rtt = ping<T>(a, args);
  stop = true;
  p.join();
  return rtt;
}

template <class T>
std::vector<double> with_pong_process(const Args& args) {
  auto t = dds(args.domain);
  const std::string domain = std::to_string(args.domain);
  std::vector<std::string> argv_s{"fleet_transport", "--role",    "pong", "--domain", domain,
                                  "--payload",       args.payload};
  std::vector<char*> argv;
  for (auto& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), environ) != 0) return {};
  std::vector<double> rtt = ping<T>(*t, args);
  t.reset();  // the pong process leaves when we are gone
  int status = 0;
  waitpid(pid, &status, 0);
  return rtt;
}

template <class T>
int run(const Args& a) {
  if (a.role == "pong") {
    auto t = dds(a.domain);
    std::atomic<bool> stop{false};
    pong<T>(*t, stop, true);
    return 0;
  }
  if (a.role == "ping") {
    auto t = dds(a.domain);
    report("DDS, other host (--role ping)", a.payload, ping<T>(*t, a));
    return 0;
  }
  {
    auto t = fleet::make_in_process_transport();
    report("in-process bus", a.payload, with_pong_thread<T>(*t, *t, a));
  }
  {
    auto x = dds(a.domain);
    auto y = dds(a.domain);
    report("DDS, two participants in one process", a.payload, with_pong_thread<T>(*x, *y, a));
  }
  report("DDS, two processes", a.payload, with_pong_process<T>(a));
  return 0;
}

std::string loadavg() {
  std::ifstream f("/proc/loadavg");
  std::string one, five, fifteen;
  f >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  CLI::App app("One-way latency (half round trip) of the fleet transport");
  app.footer(
      "Prints a Markdown table row per path: p50, p99 and max one-way latency in us.\n"
      "Example: build/bench/fleet_transport --payload pose --count 2000\n"
      "         build/bench/fleet_transport --payload image --count 500");
  app.add_option("--role", a.role, "all, ping or pong")->capture_default_str();
  app.add_option("--payload", a.payload, "pose (PoseStamped) or image (320x240 mono8)")
      ->capture_default_str();
  app.add_option("--domain", a.domain, "DDS domain")->capture_default_str();
  app.add_option("--count", a.count, "Recorded round trips")->capture_default_str();
  app.add_option("--warmup", a.warmup, "Unrecorded round trips first")->capture_default_str();
  if (auto code = aploop::bench::parse_command_line(app, argc, argv)) return *code;
  if (a.role != "all" && a.role != "ping" && a.role != "pong") {
    std::fprintf(stderr, "fleet_transport: error: --role must be all, ping or pong\n");
    return 2;
  }
  if (a.count < 1 || a.warmup < 0 || a.domain < 0 || a.domain > fleet::kMaxRosDomainId) {
    std::fprintf(stderr, "fleet_transport: error: --count >= 1, --warmup >= 0, --domain 0..232\n");
    return 2;
  }
  if (a.role != "pong") std::printf("load average: %s\n", loadavg().c_str());
  try {
    if (a.payload == "pose") return run<fleet::msg::PoseStamped>(a);
    if (a.payload == "image") return run<fleet::msg::Image>(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fleet_transport: error: %s\n", e.what());
    return 2;
  }
  std::fprintf(stderr, "fleet_transport: error: --payload must be pose or image\n");
  return 2;
}
